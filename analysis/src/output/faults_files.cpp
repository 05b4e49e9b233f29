// SPDX-License-Identifier: GPL-2.0-only
#include "output/faults_files.h"

#include <cmath>
#include <fstream>

#include "core/format.h"
#include "core/statistics.h"
#include "output/files.h"

namespace bga {

namespace {

  const char *polarity_name(int p)
  {
    return p > 0 ? "forethrust" : "backthrust";
  }

}    // namespace

void write_fault_frames_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &fields,
                            const FaultHistory &H, const WallRecord &wall,
                            const std::vector<char> &selected, const std::string &strain_dir)
{
  std::ofstream o = open_output(dir + "/frames.csv");
  o << "step,ref_step,shortening,ref_shortening,wall_x,faults,median,sigma,threshold,cell,"
       "selected,vtu\n";
  for (size_t k = 0; k < fields.size(); ++k) {
    std::string vtu = strain_dir + "/strain." + std::to_string(fields[k].step) + ".vtu";
    std::ifstream probe(vtu);
    const BandFrame &f = H.frames[k];
    o << fields[k].step << ',' << H.begin[k] << ',' << csv_num(wall.shortening_at(fields[k].step))
      << ',' << csv_num(wall.shortening_at(H.begin[k])) << ',' << csv_num(H.wall_x[k]) << ','
      << f.bands.size() << ',' << csv_num(f.median) << ',' << csv_num(f.sigma) << ','
      << csv_num(f.threshold) << ',' << csv_num(f.cell) << ',' << int(selected[k]) << ','
      << (probe ? vtu : "") << '\n';
  }
}

void write_faults_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &fields,
                      const FaultHistory &H, const WallRecord &wall)
{
  const bool fr = !H.fractures.empty();
  std::ofstream o = open_output(dir + "/faults.csv");
  o << "step,shortening,fault,polarity,dip,x_floor,z_floor,dist_wall,x_tip,z_tip,length,throw,"
       "dip_slip,interfaces,activity,ridge_fraction,score,contrast";
  if (fr) o << ",fractures_near,fractures_near_tensile,fractures_near_shear";
  o << '\n';
  for (size_t k = 0; k < fields.size(); ++k)
    for (size_t i = 0; i < H.frames[k].bands.size(); ++i) {
      const Band &b = H.frames[k].bands[i];
      o << fields[k].step << ',' << csv_num(wall.shortening_at(fields[k].step)) << ','
        << H.names[b.track] << ',' << polarity_name(b.polarity) << ',' << csv_num(b.dip) << ','
        << csv_num(b.x_floor) << ',' << csv_num(b.z_floor) << ',' << csv_num(b.dist_wall) << ','
        << csv_num(b.x_tip) << ',' << csv_num(b.z_tip) << ',' << csv_num(b.length) << ','
        << (b.interfaces ? csv_num(b.throw_v) : "nan") << ','
        << (b.interfaces ? csv_num(b.dip_slip) : "nan") << ',' << b.interfaces << ','
        << csv_num(b.activity) << ',' << csv_num(b.ridge_fraction) << ',' << csv_num(b.score) << ','
        << csv_num(b.contrast);
      if (fr) {
        const BandFractures &f = H.fractures[k][i];
        o << ',' << f.near << ',' << f.near_tensile << ',' << f.near_shear;
      }
      o << '\n';
    }
}

void write_fault_tracks_csv(const std::string &dir, const std::vector<ParticleStrainXZ> &fields,
                            const FaultHistory &H, const WallRecord &wall)
{
  std::ofstream o = open_output(dir + "/fault_tracks.csv");
  o << "fault,polarity,birth_step,birth_shortening,death_step,death_shortening,frames,dip,"
       "x_floor_birth,dist_wall_birth,max_throw,peak_activity,peak_step,peak_shortening,"
       "fractures_near,fracture_peak_step,fracture_peak_shortening,lag_shortening\n";
  for (size_t t = 0; t < H.tracks.size(); ++t) {
    const FaultTrack &tr = H.tracks[t];
    std::vector<double> dips;
    const Band *first = nullptr;
    for (const BandFrame &f : H.frames)
      for (const Band &b : f.bands)
        if (b.track == tr.id) {
          dips.push_back(b.dip);
          if (!first) first = &b;
        }
    const int64_t pk = fields[tr.peak_frame].step;
    o << H.names[t] << ',' << polarity_name(tr.polarity) << ',' << tr.birth_step << ','
      << csv_num(wall.shortening_at(tr.birth_step)) << ',' << tr.death_step << ','
      << csv_num(wall.shortening_at(tr.death_step)) << ',' << tr.frames << ','
      << csv_num(median(dips)) << ',' << csv_num(first->x_floor) << ',' << csv_num(first->dist_wall)
      << ',' << csv_num(tr.max_throw) << ',' << csv_num(tr.peak_activity) << ',' << pk << ','
      << csv_num(wall.shortening_at(pk));
    if (!H.fractures.empty() && H.fracture_peak[t] >= 0) {
      const int64_t fs = fields[H.fracture_peak[t]].step;
      o << ',' << H.fracture_total[t] << ',' << fs << ',' << csv_num(wall.shortening_at(fs)) << ','
        << csv_num(wall.shortening_at(pk) - wall.shortening_at(fs));
    } else {
      o << ",0,,nan,nan";
    }
    o << '\n';
  }
}

void write_fault_fracture_files(const std::string &dir, const std::vector<ParticleStrainXZ> &fields,
                                const FaultHistory &H, const WallRecord &wall, double min_area)
{
  {
    std::ofstream o = open_output(dir + "/fault_fractures.csv");
    o << "step,shortening,fault,since_birth,fractures,median_distance,fractures_near\n";
    for (size_t k = 0; k < fields.size(); ++k)
      for (size_t i = 0; i < H.frames[k].bands.size(); ++i) {
        const Band &b = H.frames[k].bands[i];
        const BandFractures &f = H.fractures[k][i];
        double since =
            wall.shortening_at(fields[k].step) - wall.shortening_at(H.tracks[b.track].birth_step);
        o << fields[k].step << ',' << csv_num(wall.shortening_at(fields[k].step)) << ','
          << H.names[b.track] << ',' << csv_num(since) << ',' << f.associated << ','
          << csv_num(f.median_distance) << ',' << f.near << '\n';
      }
  }
  {
    std::ofstream o = open_output(dir + "/fault_fracture_density.csv");
    o << "side,d_lo,d_hi,count,area,density,ci_lo,ci_hi\n";
    for (int side : {0, +1, -1}) {
      const char *name = side == 0 ? "both" : side > 0 ? "hanging" : "foot";
      for (const auto &b : H.density.finish(side, side == 0 ? min_area : 0.5 * min_area)) {
        double lo = 0, hi = 0;
        poisson_interval(b.count, lo, hi);
        o << name << ',' << csv_num(b.d_lo) << ',' << csv_num(b.d_hi) << ',' << csv_num(b.count)
          << ',' << csv_num(b.area) << ',' << csv_num(b.density()) << ',' << csv_num(lo / b.area)
          << ',' << csv_num(hi / b.area) << '\n';
      }
    }
  }
  {
    double r = 0, lo = 0, hi = 0, nn = 0, nfar = 0;
    const double far0 = 0.4 * H.dist_max;
    H.density.ratio(H.halfwidth, far0, H.dist_max, r, lo, hi, nn, nfar);
    std::ofstream o = open_output(dir + "/fault_fracture_ratio.csv");
    o << "near_max,far_min,far_max,fractures_near,fractures_far,ratio,ci_lo,ci_hi\n"
      << csv_num(H.halfwidth) << ',' << csv_num(far0) << ',' << csv_num(H.dist_max) << ','
      << csv_num(nn) << ',' << csv_num(nfar) << ',' << csv_num(r) << ',' << csv_num(lo) << ','
      << csv_num(hi) << '\n';
  }
}

void write_faults_summary_txt(const std::string &dir, const std::string &strain,
                              const std::vector<ParticleStrainXZ> &fields, const FaultHistory &H,
                              const WallRecord &wall, const BandParams &band)
{
  std::ofstream o = open_output(dir + "/summary.txt");
  o << "strain: " << strain << " (" << fields.size() << " frames)\n"
    << "cell " << csv_num(H.cell) << " m, k_sigma " << csv_num(band.k_sigma) << ", contrast "
    << csv_num(band.contrast) << ", min_fraction " << csv_num(band.min_fraction) << ", min_height "
    << csv_num(band.min_height) << ", dips " << csv_num(band.min_dip) << "-"
    << csv_num(band.max_dip) << " deg\n"
    << H.tracks.size() << " faults tracked\n";
  for (size_t k = 0; k < fields.size(); ++k) {
    o << "step " << fields[k].step;
    if (!wall.empty())
      o << " (" << csv_num(std::round(1000.0 * wall.shortening_at(fields[k].step)) / 10) << " %)";
    o << ": " << H.frames[k].bands.size() << " faults";
    for (const Band &b : H.frames[k].bands)
      o << " [" << H.names[b.track] << " " << polarity_name(b.polarity) << ", dip "
        << csv_num(std::round(b.dip * 10) / 10) << " deg, " << csv_num(std::round(b.dist_wall))
        << " m from the wall, activity " << csv_num(std::round(b.activity * 1000) / 1000) << "]";
    o << '\n';
  }
}

}    // namespace bga
