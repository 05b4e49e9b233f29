// SPDX-License-Identifier: GPL-2.0-only
// strain_summary.csv and strain.pvd of the strain command. See strain_files.h.
#include <cmath>
#include <cstdio>
#include <string>

#include "core/errors.h"
#include "output/strain_files.h"
#include "output/vtk_writer.h"

namespace bga {

StrainSummaryCsv::StrainSummaryCsv(const std::string &dir) :
    file_(std::fopen((dir + "/strain_summary.csv").c_str(), "w"))
{
  if (!file_) throw InputError("cannot write " + dir + "/strain_summary.csv");
  std::fprintf(
      file_.get(),
      "step,ref_step,cells,valid,open,degenerate,excluded_type,particles,particles_valid,mean_evol,"
      "mean_shear\n");
}

void StrainSummaryCsv::add(const Frame &cur, const Frame &ref, const DelaunayStrain &s)
{
  const ValidCellSums sum = valid_cell_sums(s);
  const double sw = sum.volume, se = sum.evol, ss = sum.shear;
  if (sw > 0 && !(std::isfinite(se / sw) && std::isfinite(ss / sw) && std::isfinite(sw)))
    throw InputError(cur.where() +
                     ": the mean strain of the frame (strain_summary.csv, columns "
                     "mean_evol, mean_shear) is not finite (cell volumes or strains too large)");
  std::fprintf(file_.get(), "%lld,%lld,%zu,%zu,%zu,%zu,%zu,%zu,%zu,%.10g,%.10g\n",
               static_cast<long long>(cur.step), static_cast<long long>(ref.step), s.ncells(),
               s.count[CELL_VALID], s.count[CELL_OPEN], s.count[CELL_DEGENERATE],
               s.count[CELL_TYPE], cur.natoms(), s.particles_valid, sw > 0 ? se / sw : 0.0,
               sw > 0 ? ss / sw : 0.0);
  std::fflush(file_.get());
}

void StrainCollection::add(int64_t step, const std::string &tag)
{
  entries_.emplace_back(static_cast<double>(step), "strain." + tag + ".vtu");
  write_pvd(dir_ + "/strain.pvd", entries_, kStrainDefinitions);
}

void StrainCollection::finish()
{
  if (entries_.empty()) write_pvd(dir_ + "/strain.pvd", entries_, kStrainDefinitions);
}

}    // namespace bga
