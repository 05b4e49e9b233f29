// SPDX-License-Identifier: GPL-2.0-only
// The files of the faults command. See faults_files.h.
#include "output/faults_files.h"

#include <fstream>

#include "core/format.h"
#include "output/files.h"

namespace bga {

void write_shear_grid(const std::string &dir, const ParticleStrainXZ &f, const StrainGrid &g,
                      const FrameFaults &ff)
{
  std::ofstream o = open_output(dir + "/shear_grid." + std::to_string(f.step) + ".csv");
  o << "# x0 z0 h nx nz threshold median step\n# " << csv_num(g.x0) << ' ' << csv_num(g.z0) << ' '
    << csv_num(g.h) << ' ' << g.nx << ' ' << g.nz << ' ' << csv_num(ff.threshold) << ' '
    << csv_num(ff.median) << ' ' << f.step << '\n';
  for (int iz = 0; iz < g.nz; ++iz) {
    for (int ix = 0; ix < g.nx; ++ix)
      o << (ix ? "," : "") << csv_num(g.value[static_cast<size_t>(iz) * g.nx + ix]);
    o << '\n';
  }
}

void write_faults_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &fields,
                      const std::vector<std::vector<FaultActivity>> &rows, bool with_fractures)
{
  std::ofstream o = open_output(dir + "/faults.csv");
  o << "step,fault,detected,x_floor,dip_deg,dip_dir,length,x0,z0,x1,z1,shear_share,vol_share,"
       "concentration,active,dominant";
  if (with_fractures) o << ",fractures";
  o << '\n';
  for (size_t k = 0; k < fields.size(); ++k)
    for (size_t t = 0; t < rows[k].size(); ++t) {
      const FaultActivity &r = rows[k][t];
      const FaultLine &L = r.line;
      o << fields[k].step << ',' << t + 1 << ',' << (r.detected ? 1 : 0) << ','
        << csv_num(L.x_floor) << ',' << csv_num(L.dip_deg()) << ',' << L.dip_dir() << ','
        << csv_num(L.length()) << ',' << csv_num(L.x_floor + L.tmin * L.ux) << ','
        << csv_num(L.z_floor + L.tmin * L.uz) << ',' << csv_num(L.x_floor + L.tmax * L.ux) << ','
        << csv_num(L.z_floor + L.tmax * L.uz) << ',' << csv_num(r.share.share) << ','
        << csv_num(r.share.vol_share) << ',' << csv_num(r.concentration) << ','
        << (r.active ? 1 : 0) << ',' << (r.dominant ? 1 : 0);
      if (with_fractures) o << ',' << r.fractures;
      o << '\n';
    }
}

void write_faults_summary_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &fields,
                              const std::vector<std::vector<FaultActivity>> &rows,
                              const std::vector<size_t> &ref, bool with_fractures)
{
  std::ofstream o = open_output(dir + "/faults_summary.csv");
  o << "fault,first_detected,last_detected,n_detected,first_active,last_active,n_active,"
       "peak_step,peak_share,x_floor,dip_deg,dip_dir,length";
  if (with_fractures) o << ",fractures_in_strip";
  o << '\n';
  for (size_t t = 0; t < ref.size(); ++t) {
    int64_t fd = -1, ld = -1, fa = -1, la = -1, nd = 0, na = 0, nfr = 0;
    for (size_t k = 0; k < fields.size(); ++k) {
      const FaultActivity &r = rows[k][t];
      if (r.detected) {
        if (fd < 0) fd = fields[k].step;
        ld = fields[k].step;
        ++nd;
      }
      if (r.active) {
        if (fa < 0) fa = fields[k].step;
        la = fields[k].step;
        ++na;
      }
      nfr += r.fractures;
    }
    const FaultActivity &r = rows[ref[t]][t];
    o << t + 1 << ',' << fd << ',' << ld << ',' << nd << ',' << fa << ',' << la << ',' << na << ','
      << fields[ref[t]].step << ',' << csv_num(r.share.share) << ',' << csv_num(r.line.x_floor)
      << ',' << csv_num(r.line.dip_deg()) << ',' << r.line.dip_dir() << ','
      << csv_num(r.line.length());
    if (with_fractures) o << ',' << nfr;
    o << '\n';
  }
}

void write_fault_density_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &fields,
                             const std::vector<size_t> &ref,
                             const std::vector<std::vector<DensityBin>> &profiles)
{
  std::ofstream o = open_output(dir + "/fault_fracture_density.csv");
  o << "fault,ref_step,d_lo,d_hi,count,area,density,count_hw,area_hw,density_hw,count_fw,area_fw,"
       "density_fw\n";
  for (size_t t = 0; t < profiles.size(); ++t) {
    const size_t k = ref[t];
    for (const auto &b : profiles[t])
      o << t + 1 << ',' << fields[k].step << ',' << csv_num(b.d_lo) << ',' << csv_num(b.d_hi) << ','
        << b.count << ',' << csv_num(b.area) << ',' << csv_num(b.density()) << ',' << b.count_hw
        << ',' << csv_num(b.area_hw) << ',' << csv_num(b.density_hw()) << ',' << b.count_fw << ','
        << csv_num(b.area_fw) << ',' << csv_num(b.density_fw()) << '\n';
  }
}

void write_faults_summary_txt(const std::string &dir, const std::string &strain,
                              const std::string &column, const FaultParams &p,
                              const std::vector<ParticleStrainXZ> &fields,
                              const FaultSeries &series,
                              const std::vector<std::vector<FaultActivity>> &rows)
{
  std::ofstream o = open_output(dir + "/summary.txt");
  o << "strain: " << strain << " (" << fields.size() << " frames, column " << column << ")\n"
    << "cell " << csv_num(p.cell) << ", k " << p.k << ", halfwidth " << csv_num(p.halfwidth)
    << ", min_cells " << p.min_cells << ", min_length " << csv_num(p.min_length) << ", min_dip "
    << p.min_dip << ", active_ratio " << p.active_ratio << "\n";
  for (size_t k = 0; k < fields.size(); ++k) {
    const FrameFaults &ff = series.frames[k];
    o << "step " << fields[k].step << ": threshold " << csv_num(ff.threshold) << ", hot cells "
      << ff.hot_cells << ", components " << ff.components << ", flat/rejected " << ff.rejected_flat
      << ", faults";
    for (size_t s = 0; s < ff.segments.size(); ++s) {
      const FaultLine &L = ff.segments[s].line;
      o << " [" << series.track[k][s] << ": x_floor " << csv_num(L.x_floor) << ", dip "
        << csv_num(L.dip_deg()) << (L.dip_dir() < 0 ? " toward -x" : " toward +x") << ", length "
        << csv_num(L.length()) << "]";
    }
    o << ", active:";
    for (size_t t = 0; t < rows[k].size(); ++t)
      if (rows[k][t].active) o << ' ' << t + 1;
    o << '\n';
  }
}

}    // namespace bga
