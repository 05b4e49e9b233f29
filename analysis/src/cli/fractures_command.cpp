// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze fractures: options, then read, count, find peaks, correlate, write.
// Methods and outputs: doc/analysis_fractures_faults.md.
#include "cli/fractures_command.h"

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
#include "faults/faults.h"
#include "fractures/fractures.h"
#include "io/fracture_log.h"
#include "io/strain_dumps.h"
#include "output/files.h"
#include "output/plot.h"

namespace bga {

const char* const kFracturesUsage =
    "usage: bondgran-analyze fractures [options] --out DIR FILE\n"
    "\n"
    "Statistics of a bondgran/fracture event file FILE.\n"
    "  --out DIR            output directory (created)\n"
    "  --interval STEPS     interval length (default: spacing of the strain dumps with\n"
    "                       --strain, else 1/50 of the step range rounded to 1,2,2.5,5 x 10^k)\n"
    "  --strain DIR         strain dumps of 'bondgran-analyze strain' (DIR/particles.*.dump,\n"
    "                       or a file / '*' pattern): fracture-strain correlation per dump\n"
    "  --strain-column C    per-particle strain measure to correlate (default shear)\n"
    "  --cell H             x-z cell size of the correlation grid (default 4 x the median\n"
    "                       particle diameter, or 1/100 of the x extent without radii)\n"
    "  --peak-k K           peak threshold median + K * robust sigma (default 3)\n"
    "  --peak-sep N         minimum separation of peaks in intervals (default 2)\n"
    "  --max-intervals N    largest number of intervals accepted (default 1000000)\n"
    "  --max-cells N        largest correlation grid (cells) accepted (default 4000000)\n"
    "  --max-line-bytes N   longest accepted text line (default 1048576)\n"
    "  --no-plots           CSV only\n"
    "outputs: fractures_per_interval.csv peaks.csv fracture_events.csv summary.txt\n"
    "         fracture_strain_correlation.csv fracture_strain_cells.csv (with --strain), PNGs\n";

FracturesCommandOptions parse_fractures_options(int argc, char** argv)
{
    FracturesCommandOptions opt;
    ArgReader args(argc, argv);
    while (args.next()) {
        const std::string& a = args.arg();
        if (a == "--help" || a == "-h") {
            opt.help = true;
            return opt;
        } else if (a == "--out") opt.out = args.value();
        else if (a == "--interval") {
            opt.interval = args.integer();
            if (opt.interval <= 0) throw UsageError("--interval must be positive");
        } else if (a == "--strain") opt.strain = args.value();
        else if (a == "--strain-column") opt.column = args.value();
        else if (a == "--cell") {
            opt.cell = args.number();
            if (!(opt.cell > 0)) throw UsageError("--cell must be positive");
        } else if (a == "--peak-k") {
            opt.peak_k = args.number();
            if (!(opt.peak_k >= 0)) throw UsageError("--peak-k must be >= 0");
        } else if (a == "--peak-sep") {
            opt.peak_sep = args.integer();
            if (opt.peak_sep < 1) throw UsageError("--peak-sep must be >= 1");
        } else if (a == "--max-intervals") {
            opt.max_intervals = args.integer();
            if (opt.max_intervals < 1) throw UsageError("--max-intervals must be positive");
        } else if (a == "--max-cells") {
            opt.max_cells = args.integer();
            if (opt.max_cells < 1) throw UsageError("--max-cells must be positive");
        } else if (a == "--max-line-bytes") {
            opt.max_line = args.integer();
            if (opt.max_line < 64) throw UsageError("--max-line-bytes must be >= 64");
        } else if (args.is_option()) args.unknown_option();
        else if (!opt.file.empty()) throw UsageError("more than one fracture file given");
        else opt.file = a;
    }
    if (opt.out.empty()) throw UsageError("--out DIR is required");
    if (opt.file.empty()) throw UsageError("no fracture file given");
    return opt;
}

int run_fractures(const FracturesCommandOptions& opt)
{
    const std::string &out = opt.out, &file = opt.file, &strain = opt.strain, &column = opt.column;
    int64_t interval = opt.interval;
    double cell = opt.cell;
    const double peak_k = opt.peak_k;
    const int64_t peak_sep = opt.peak_sep, max_intervals = opt.max_intervals, max_cells = opt.max_cells,
                  max_line = opt.max_line;

    FractureReadInfo info;
    std::vector<FractureEvent> ev = read_fractures(file, &info, static_cast<size_t>(max_line));
    if (info.superseded > 0)
        std::cerr << "fractures: note: " << info.superseded
                  << " events superseded by a restarted block were dropped\n";

    std::vector<ParticleStrainXZ> fields;
    if (!strain.empty()) fields = read_strain_dumps(strain, column, static_cast<size_t>(max_line));

    // ---- intervals
    std::vector<int64_t> dsteps;
    for (const auto& f : fields) dsteps.push_back(f.step);
    int64_t spacing = 0;
    if (dsteps.size() >= 2) {
        std::vector<double> d;
        for (size_t k = 1; k < dsteps.size(); ++k) d.push_back(step_diff(dsteps[k], dsteps[k - 1]));
        double md = median(d);
        spacing = md < 9.2e18 ? static_cast<int64_t>(std::llround(md)) : INT64_MAX;
    }
    int64_t first = ev.empty() ? 0 : ev.front().step, last = ev.empty() ? 0 : ev.back().step;
    IntervalGrid grid;
    std::string interval_source;
    try {
    if (interval > 0) {
        interval_source = "given";
    } else if (spacing > 0) {
        interval = spacing;
        interval_source = "strain dump spacing";
    } else {
        int64_t lo = first, hi = last;
        if (!dsteps.empty()) { lo = std::min(lo, dsteps.front()); hi = std::max(hi, dsteps.back()); }
        interval = nice_interval(step_diff(hi, lo) / 50.0);
        interval_source = "1/50 of the step range";
    }
    if (interval_source == "strain dump spacing") {
        // intervals end at the dump steps (128-bit arithmetic: no overflow)
        using i128 = __int128;
        grid.interval = interval;
        i128 origin = static_cast<i128>(dsteps.front()) - interval;
        if (!ev.empty() && first < origin) origin -= interval * ((origin - first + interval - 1) / interval);
        if (origin < INT64_MIN)
            throw InputError("the intervals of " + std::to_string(interval) + " steps ending at the strain dump "
                             "steps would begin before step " + std::to_string(INT64_MIN));
        grid.origin = static_cast<int64_t>(origin);
        int64_t hi = std::max(last, dsteps.back());
        i128 count = std::max<i128>(1, (static_cast<i128>(hi) - origin + interval - 1) / interval);
        if (count > INT64_MAX)
            throw InputError("more than 2^63 intervals of " + std::to_string(interval) +
                             " steps: more than --max-intervals " + std::to_string(max_intervals));
        grid.count = static_cast<int64_t>(count);
        check_interval_grid(grid, max_intervals);
    } else {
        int64_t lo = first, hi = last;
        if (!dsteps.empty()) { lo = std::min(lo, sat_sub(dsteps.front(), interval)); hi = std::max(hi, dsteps.back()); }
        grid = make_interval_grid(lo, hi, interval, max_intervals);
    }
    } catch (const InputError& e) {
        // name the input whose steps made the grid
        throw InputError("fracture file " + file + (strain.empty() ? "" : " and strain dumps " + strain) + ": " +
                         e.what());
    }
    std::vector<IntervalCount> counts = count_per_interval(ev, grid);
    std::vector<double> series;
    for (const auto& c : counts) series.push_back(static_cast<double>(c.total));
    PeakResult pk = find_peaks(series, peak_k, peak_sep);

    make_output_dir(out);
    {
        std::ofstream o = open_output(out + "/fractures_per_interval.csv");
        o << "step_begin,step_end,total,tensile,shear,shear_share,energy,cumulative,peak\n";
        int64_t cum = 0;
        std::vector<int> peak_of(counts.size(), 0);
        for (size_t p = 0; p < pk.peaks.size(); ++p)
            peak_of[static_cast<size_t>(pk.peaks[p].index)] = static_cast<int>(p + 1);
        for (size_t k = 0; k < counts.size(); ++k) {
            const auto& c = counts[k];
            cum += c.total;
            o << c.step_begin << ',' << c.step_end << ',' << c.total << ',' << c.tensile << ','
              << c.shear << ',' << csv_num(c.shear_share) << ',' << csv_num(c.energy) << ',' << cum
              << ',' << peak_of[k] << '\n';
        }
    }
    {
        std::ofstream o = open_output(out + "/peaks.csv");
        o << "peak,step_begin,step_end,total,shear_share,extent_begin,extent_end,extent_total,"
             "threshold,median,sigma\n";
        for (size_t p = 0; p < pk.peaks.size(); ++p) {
            const Peak& q = pk.peaks[p];
            const auto& c = counts[static_cast<size_t>(q.index)];
            int64_t ext = 0;
            for (int64_t k = q.first; k <= q.last; ++k) ext += counts[static_cast<size_t>(k)].total;
            o << p + 1 << ',' << c.step_begin << ',' << c.step_end << ',' << c.total << ','
              << csv_num(c.shear_share) << ',' << counts[static_cast<size_t>(q.first)].step_begin << ','
              << counts[static_cast<size_t>(q.last)].step_end << ',' << ext << ','
              << csv_num(pk.threshold) << ',' << csv_num(pk.median) << ',' << csv_num(pk.sigma) << '\n';
        }
    }
    {
        std::ofstream o = open_output(out + "/fracture_events.csv");
        o << "step,interval,mode,x,y,z,energy\n";
        for (const auto& e : ev)
            o << e.step << ',' << grid.index(e.step) << ',' << e.mode << ',' << csv_num(e.x) << ','
              << csv_num(e.y) << ',' << csv_num(e.z) << ',' << csv_num(e.energy) << '\n';
    }

    // ---- fracture / strain correlation
    double pooled_p = std::numeric_limits<double>::quiet_NaN(), pooled_s = pooled_p;
    if (!fields.empty()) {
        double x0 = std::numeric_limits<double>::max(), z0 = x0, xmax = -x0;
        for (const auto& f : fields)
            for (size_t i = 0; i < f.x.size(); ++i) {
                x0 = std::min(x0, f.x[i]);
                xmax = std::max(xmax, f.x[i]);
                z0 = std::min(z0, f.z[i]);
            }
        if (!(cell > 0)) {
            double d = median_diameter(fields.front());
            cell = std::isfinite(d) && d > 0 ? 4.0 * d : (xmax - x0) / 100.0;
            if (!(cell > 0)) cell = 1.0;
        }
        std::ofstream o = open_output(out + "/fracture_strain_correlation.csv");
        std::ofstream oc = open_output(out + "/fracture_strain_cells.csv");
        o << "step_begin,step_end,n_cells,n_fractures,pearson,spearman\n";
        oc << "step_end,count,mean_strain\n";
        std::vector<double> all_c, all_s;
        for (size_t k = 0; k < fields.size(); ++k) {
            int64_t end = fields[k].step;
            int64_t begin = k > 0 ? fields[k - 1].step : sat_sub(end, interval);
            std::vector<FractureEvent> sel;
            for (const auto& e : ev)
                if (e.step > begin && e.step <= end) sel.push_back(e);
            CellCorrelation cc = correlate_cells(fields[k], sel, cell, x0, z0, max_cells);
            o << begin << ',' << end << ',' << cc.n_cells << ',' << cc.n_fractures << ','
              << csv_num(cc.pearson) << ',' << csv_num(cc.spearman) << '\n';
            for (size_t j = 0; j < cc.counts.size(); ++j)
                oc << end << ',' << csv_num(cc.counts[j]) << ',' << csv_num(cc.mean_strain[j]) << '\n';
            all_c.insert(all_c.end(), cc.counts.begin(), cc.counts.end());
            all_s.insert(all_s.end(), cc.mean_strain.begin(), cc.mean_strain.end());
        }
        pooled_p = pearson(all_c, all_s);
        pooled_s = spearman(all_c, all_s);
    }

    {
        std::ofstream o = open_output(out + "/summary.txt");
        int64_t nt = 0, ns = 0;
        for (const auto& e : ev) (e.mode == 2 ? ns : nt)++;
        o << "fracture file: " << file << "\n"
          << "header blocks: " << info.header_blocks << ", superseded events dropped: "
          << info.superseded << "\n"
          << "events: " << ev.size() << " (tensile " << nt << ", shear " << ns << ", shear share "
          << csv_num(ev.empty() ? std::nan("") : static_cast<double>(ns) / ev.size()) << ")\n"
          << "interval: " << grid.interval << " steps (" << interval_source << "), origin "
          << grid.origin << ", " << grid.count << " intervals\n"
          << "peak threshold: median " << csv_num(pk.median) << " + " << peak_k << " x sigma "
          << csv_num(pk.sigma) << " = " << csv_num(pk.threshold) << ", min separation " << peak_sep
          << " intervals\n";
        for (size_t p = 0; p < pk.peaks.size(); ++p) {
            const auto& c = counts[static_cast<size_t>(pk.peaks[p].index)];
            o << "peak " << p + 1 << ": steps " << c.step_begin << "-" << c.step_end << ", "
              << c.total << " fractures, shear share " << csv_num(c.shear_share) << "\n";
        }
        if (!fields.empty())
            o << "fracture/strain (" << column << ") correlation, cell " << csv_num(cell)
              << ", pooled over " << fields.size() << " strain increments: pearson "
              << csv_num(pooled_p) << ", spearman " << csv_num(pooled_s) << "\n";
    }
    std::cout << "fractures: " << ev.size() << " events, " << counts.size() << " intervals of "
              << grid.interval << " steps, " << pk.peaks.size() << " peaks";
    if (!fields.empty()) std::cout << ", pooled spearman " << csv_num(pooled_s);
    std::cout << " -> " << out << "\n";

    run_plot("fractures.py", {out});
    return 0;
}

}  // namespace bga
