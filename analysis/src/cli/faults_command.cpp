// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze faults: options, then detection and tracking per frame, activity of
// every fault in every frame, fracture density, and the files.
// Methods and outputs: doc/analysis_fractures_faults.md.
#include "cli/faults_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include "cli/args.h"
#include "core/errors.h"
#include "core/format.h"
#include "core/statistics.h"
#include "core/steps.h"
#include "io/fracture_log.h"
#include "io/strain_dumps.h"
#include "output/files.h"
#include "output/plot.h"

namespace bga {

const char* const kFaultsUsage =
    "usage: bondgran-analyze faults --strain DIR [--fractures FILE] [options] --out DIR\n"
    "\n"
    "Detects localised shear bands (faults) on the x-z section of each strain increment,\n"
    "tracks them through the frames, and (with --fractures) measures fracture density\n"
    "against distance from each fault.\n"
    "  --strain DIR        strain dumps of 'bondgran-analyze strain' (DIR/particles.*.dump,\n"
    "                      or a file / '*' pattern)\n"
    "  --fractures FILE    bondgran/fracture event file\n"
    "  --out DIR           output directory (created)\n"
    "  --strain-column C   per-particle measure (default shear)\n"
    "  --cell H            grid cell (default 2 x median particle diameter; x extent/200\n"
    "                      without a radius column)\n"
    "  --k K               hot cells: mean > median + K * robust sigma (default 3)\n"
    "  --min-cells N       minimum cells per fault (default 6)\n"
    "  --min-length L      minimum fault length (default 5 cells)\n"
    "  --min-dip DEG       flatter bands are not reported (default 10)\n"
    "  --halfwidth W       half-width of a fault strip (default 2 cells)\n"
    "  --track-dx D        tracking: max change of x_floor (default 5 cells)\n"
    "  --track-dip DEG     tracking: max change of dip (default 10)\n"
    "  --active-ratio R    active: shear share >= R x volume share of the strip (default 2)\n"
    "  --dist-bin B        distance bin of the density profile (default 1 cell)\n"
    "  --dist-max D        largest distance of the profile (default 15 cells)\n"
    "  --max-cells N       largest grid (cells) accepted (default 4000000)\n"
    "  --max-line-bytes N  longest accepted text line (default 1048576)\n"
    "  --no-plots          CSV only\n"
    "outputs: faults.csv faults_summary.csv shear_grid.<step>.csv summary.txt\n"
    "         fault_fracture_density.csv (with --fractures), PNGs\n";

namespace {

double positive(ArgReader& args)
{
    double d = args.number();
    if (!(d > 0)) throw UsageError(args.arg() + " must be positive");
    return d;
}

}  // namespace

FaultsCommandOptions parse_faults_options(int argc, char** argv)
{
    FaultsCommandOptions opt;
    FaultParams& prm = opt.params;
    ArgReader args(argc, argv);
    while (args.next()) {
        const std::string& a = args.arg();
        if (a == "--help" || a == "-h") {
            opt.help = true;
            return opt;
        } else if (a == "--out") opt.out = args.value();
        else if (a == "--strain") opt.strain = args.value();
        else if (a == "--fractures") opt.fractures = args.value();
        else if (a == "--strain-column") opt.column = args.value();
        else if (a == "--cell") prm.cell = positive(args);
        else if (a == "--k") {
            prm.k = args.number();
            if (!(prm.k >= 0)) throw UsageError("--k must be >= 0");
        } else if (a == "--min-cells") {
            int64_t n = args.integer();
            if (n < 2 || n > 1000000) throw UsageError("--min-cells must be in 2..1000000");
            prm.min_cells = static_cast<int>(n);
        } else if (a == "--min-length") prm.min_length = positive(args);
        else if (a == "--min-dip") {
            prm.min_dip = args.number();
            if (!(prm.min_dip >= 0 && prm.min_dip < 90)) throw UsageError("--min-dip must be in [0, 90)");
        } else if (a == "--halfwidth") prm.halfwidth = positive(args);
        else if (a == "--track-dx") prm.track_dx = positive(args);
        else if (a == "--track-dip") prm.track_dip = positive(args);
        else if (a == "--active-ratio") prm.active_ratio = positive(args);
        else if (a == "--dist-bin") opt.dist_bin = positive(args);
        else if (a == "--dist-max") opt.dist_max = positive(args);
        else if (a == "--max-cells") {
            opt.max_cells = args.integer();
            if (opt.max_cells < 1) throw UsageError("--max-cells must be positive");
        } else if (a == "--max-line-bytes") {
            opt.max_line = args.integer();
            if (opt.max_line < 64) throw UsageError("--max-line-bytes must be >= 64");
        } else if (args.is_option()) args.unknown_option();
        else throw UsageError("unexpected argument " + a);
    }
    if (opt.strain.empty()) throw UsageError("--strain DIR is required");
    if (opt.out.empty()) throw UsageError("--out DIR is required");
    return opt;
}

int run_faults(const FaultsCommandOptions& opt)
{
    const std::string &out = opt.out, &strain = opt.strain, &fracfile = opt.fractures, &column = opt.column;
    const FaultParams& prm = opt.params;
    double dist_bin = opt.dist_bin, dist_max = opt.dist_max;
    const int64_t max_cells = opt.max_cells, max_line = opt.max_line;

    std::vector<FractureEvent> ev;
    if (!fracfile.empty()) ev = read_fractures(fracfile, nullptr, static_cast<size_t>(max_line));
    std::vector<ParticleStrainXZ> fields = read_strain_dumps(strain, column, static_cast<size_t>(max_line));

    double h = prm.cell;
    if (!(h > 0)) {
        double d = median_diameter(fields.front());
        if (std::isfinite(d) && d > 0) h = 2.0 * d;
        else {
            auto mm = std::minmax_element(fields.front().x.begin(), fields.front().x.end());
            h = (*mm.second - *mm.first) / 200.0;
        }
        if (!(h > 0)) throw InputError("cannot choose a grid cell size (give --cell)");
    }
    const FaultParams p = resolve_params(prm, h);
    if (!(dist_bin > 0)) dist_bin = h;
    if (!(dist_max > 0)) dist_max = 15.0 * h;
    if (!(dist_max / dist_bin <= 1e6)) throw UsageError("--dist-max / --dist-bin must be at most 1e6 bins");

    make_output_dir(out);

    // increments: (begin, end]
    std::vector<int64_t> begin(fields.size());
    {
        std::vector<double> d;
        for (size_t k = 1; k < fields.size(); ++k) d.push_back(step_diff(fields[k].step, fields[k - 1].step));
        double md = d.empty() ? 0.0 : median(d);
        int64_t spacing = md < 9.2e18 ? static_cast<int64_t>(std::llround(md)) : INT64_MAX;
        for (size_t k = 0; k < fields.size(); ++k)
            begin[k] = k > 0 ? fields[k - 1].step
                             : (spacing > 0 ? sat_sub(fields[0].step, spacing) : std::numeric_limits<int64_t>::min());
    }

    // ---- pass 1: detection and tracking
    std::vector<TrackState> tracks;
    std::vector<FrameFaults> ff(fields.size());
    std::vector<std::vector<int>> ids(fields.size());
    std::vector<double> zfloor(fields.size());
    for (size_t k = 0; k < fields.size(); ++k) {
        const ParticleStrainXZ& f = fields[k];
        zfloor[k] = *std::min_element(f.z.begin(), f.z.end());
        StrainGrid g = rasterise(f, h, max_cells);
        ff[k] = detect_faults(g, zfloor[k], p);
        ids[k] = match_tracks(tracks, ff[k].segments, f.step, p);
        std::ofstream o = open_output(out + "/shear_grid." + std::to_string(f.step) + ".csv");
        o << "# x0 z0 h nx nz threshold median step\n# " << csv_num(g.x0) << ' ' << csv_num(g.z0) << ' '
          << csv_num(g.h) << ' ' << g.nx << ' ' << g.nz << ' ' << csv_num(ff[k].threshold) << ' '
          << csv_num(ff[k].median) << ' ' << f.step << '\n';
        for (int iz = 0; iz < g.nz; ++iz) {
            for (int ix = 0; ix < g.nx; ++ix)
                o << (ix ? "," : "") << csv_num(g.value[static_cast<size_t>(iz) * g.nx + ix]);
            o << '\n';
        }
    }

    // geometry of track t in frame k: detected there, else the nearest frame
    // in which it was detected (earlier preferred on ties)
    const size_t nt = tracks.size();
    std::vector<std::vector<int>> seg_of(fields.size(), std::vector<int>(nt, -1));
    for (size_t k = 0; k < fields.size(); ++k)
        for (size_t s = 0; s < ids[k].size(); ++s) seg_of[k][static_cast<size_t>(ids[k][s] - 1)] = static_cast<int>(s);
    auto geometry = [&](size_t k, size_t t, bool& detected) -> FaultLine {
        detected = seg_of[k][t] >= 0;
        for (size_t dk = 0; dk < fields.size(); ++dk) {
            if (k >= dk && seg_of[k - dk][t] >= 0) return ff[k - dk].segments[static_cast<size_t>(seg_of[k - dk][t])].line;
            if (k + dk < fields.size() && seg_of[k + dk][t] >= 0)
                return ff[k + dk].segments[static_cast<size_t>(seg_of[k + dk][t])].line;
        }
        return tracks[t].line;
    };

    // ---- pass 2: activity of every fault in every frame
    struct Row {
        FaultLine L;
        bool detected = false;
        StripShare sh;
        double conc = 0;
        bool active = false, dominant = false;
        int64_t nfrac = 0;
    };
    std::vector<std::vector<Row>> rows(fields.size(), std::vector<Row>(nt));
    for (size_t k = 0; k < fields.size(); ++k) {
        double best = -1;
        size_t bt = 0;
        // events of the increment (begin, end]; ev is sorted by step
        auto by_step = [](const FractureEvent& e, int64_t s) { return e.step <= s; };
        const size_t ev_lo = static_cast<size_t>(
            std::lower_bound(ev.begin(), ev.end(), begin[k], by_step) - ev.begin());
        const size_t ev_hi = static_cast<size_t>(
            std::lower_bound(ev.begin(), ev.end(), fields[k].step, by_step) - ev.begin());
        for (size_t t = 0; t < nt; ++t) {
            Row& r = rows[k][t];
            r.L = geometry(k, t, r.detected);
            r.sh = strip_share(fields[k], r.L, p.halfwidth, 0.5 * h);
            r.conc = r.sh.vol_share > 0 ? r.sh.share / r.sh.vol_share : std::nan("");
            r.active = r.conc >= p.active_ratio;
            if (r.sh.share > best) { best = r.sh.share; bt = t; }
            for (size_t j = ev_lo; j < ev_hi; ++j) {
                const FractureEvent& e = ev[j];
                double d = r.L.distance(e.x, e.z), a = r.L.along(e.x, e.z);
                if (std::abs(d) <= p.halfwidth && a >= r.L.tmin - 0.5 * h && a <= r.L.tmax + 0.5 * h) ++r.nfrac;
            }
        }
        if (nt > 0 && best > 0) rows[k][bt].dominant = true;
    }

    {
        std::ofstream o = open_output(out + "/faults.csv");
        o << "step,fault,detected,x_floor,dip_deg,dip_dir,length,x0,z0,x1,z1,shear_share,vol_share,"
             "concentration,active,dominant";
        if (!fracfile.empty()) o << ",fractures";
        o << '\n';
        for (size_t k = 0; k < fields.size(); ++k)
            for (size_t t = 0; t < nt; ++t) {
                const Row& r = rows[k][t];
                const FaultLine& L = r.L;
                o << fields[k].step << ',' << t + 1 << ',' << (r.detected ? 1 : 0) << ','
                  << csv_num(L.x_floor) << ',' << csv_num(L.dip_deg()) << ',' << L.dip_dir() << ','
                  << csv_num(L.length()) << ',' << csv_num(L.x_floor + L.tmin * L.ux) << ','
                  << csv_num(L.z_floor + L.tmin * L.uz) << ',' << csv_num(L.x_floor + L.tmax * L.ux) << ','
                  << csv_num(L.z_floor + L.tmax * L.uz) << ',' << csv_num(r.sh.share) << ','
                  << csv_num(r.sh.vol_share) << ',' << csv_num(r.conc) << ',' << (r.active ? 1 : 0) << ','
                  << (r.dominant ? 1 : 0);
                if (!fracfile.empty()) o << ',' << r.nfrac;
                o << '\n';
            }
    }

    // per-fault summary; reference frame = largest shear share
    std::vector<size_t> ref(nt, 0);
    {
        std::ofstream o = open_output(out + "/faults_summary.csv");
        o << "fault,first_detected,last_detected,n_detected,first_active,last_active,n_active,"
             "peak_step,peak_share,x_floor,dip_deg,dip_dir,length";
        if (!fracfile.empty()) o << ",fractures_in_strip";
        o << '\n';
        for (size_t t = 0; t < nt; ++t) {
            int64_t fd = -1, ld = -1, fa = -1, la = -1, nd = 0, na = 0, nfr = 0;
            double bs = -1;
            for (size_t k = 0; k < fields.size(); ++k) {
                const Row& r = rows[k][t];
                if (r.detected) { if (fd < 0) fd = fields[k].step; ld = fields[k].step; ++nd; }
                if (r.active) { if (fa < 0) fa = fields[k].step; la = fields[k].step; ++na; }
                if (r.sh.share > bs) { bs = r.sh.share; ref[t] = k; }
                nfr += r.nfrac;
            }
            const Row& r = rows[ref[t]][t];
            o << t + 1 << ',' << fd << ',' << ld << ',' << nd << ',' << fa << ',' << la << ',' << na << ','
              << fields[ref[t]].step << ',' << csv_num(r.sh.share) << ',' << csv_num(r.L.x_floor) << ','
              << csv_num(r.L.dip_deg()) << ',' << r.L.dip_dir() << ',' << csv_num(r.L.length());
            if (!fracfile.empty()) o << ',' << nfr;
            o << '\n';
        }
    }

    if (!fracfile.empty()) {
        std::ofstream o = open_output(out + "/fault_fracture_density.csv");
        o << "fault,ref_step,d_lo,d_hi,count,area,density,count_hw,area_hw,density_hw,count_fw,area_fw,"
             "density_fw\n";
        for (size_t t = 0; t < nt; ++t) {
            const size_t k = ref[t];
            MaterialColumns m = material_columns(fields[k], h, max_cells);
            auto bins = density_profile(rows[k][t].L, ev, dist_bin, dist_max, m);
            for (const auto& b : bins)
                o << t + 1 << ',' << fields[k].step << ',' << csv_num(b.d_lo) << ',' << csv_num(b.d_hi) << ','
                  << b.count << ',' << csv_num(b.area) << ',' << csv_num(b.density()) << ',' << b.count_hw
                  << ',' << csv_num(b.area_hw) << ',' << csv_num(b.density_hw()) << ',' << b.count_fw << ','
                  << csv_num(b.area_fw) << ',' << csv_num(b.density_fw()) << '\n';
        }
    }

    {
        std::ofstream o = open_output(out + "/summary.txt");
        o << "strain: " << strain << " (" << fields.size() << " frames, column " << column << ")\n"
          << "cell " << csv_num(h) << ", k " << p.k << ", halfwidth " << csv_num(p.halfwidth) << ", min_cells "
          << p.min_cells << ", min_length " << csv_num(p.min_length) << ", min_dip " << p.min_dip
          << ", active_ratio " << p.active_ratio << "\n";
        for (size_t k = 0; k < fields.size(); ++k) {
            o << "step " << fields[k].step << ": threshold " << csv_num(ff[k].threshold) << ", hot cells "
              << ff[k].hot_cells << ", components " << ff[k].components << ", flat/rejected "
              << ff[k].rejected_flat << ", faults";
            for (size_t s = 0; s < ff[k].segments.size(); ++s) {
                const FaultLine& L = ff[k].segments[s].line;
                o << " [" << ids[k][s] << ": x_floor " << csv_num(L.x_floor) << ", dip " << csv_num(L.dip_deg())
                  << (L.dip_dir() < 0 ? " toward -x" : " toward +x") << ", length " << csv_num(L.length()) << "]";
            }
            o << ", active:";
            for (size_t t = 0; t < nt; ++t)
                if (rows[k][t].active) o << ' ' << t + 1;
            o << '\n';
        }
    }
    std::cout << "faults: " << fields.size() << " frames, " << nt << " faults tracked -> " << out << "\n";
    run_plot("faults.py", {out});
    return 0;
}

}  // namespace bga
