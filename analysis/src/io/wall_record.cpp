// SPDX-License-Identifier: GPL-2.0-only
#include "io/wall_record.h"

#include "core/errors.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace bga {

namespace {

  double interp(const WallRecord &w, const std::vector<double> &v, int64_t s)
  {
    if (w.step.empty()) return std::numeric_limits<double>::quiet_NaN();
    if (s <= w.step.front()) return v.front();
    if (s >= w.step.back()) return v.back();
    size_t j = std::upper_bound(w.step.begin(), w.step.end(), s) - w.step.begin();
    double a =
        static_cast<double>(s - w.step[j - 1]) / static_cast<double>(w.step[j] - w.step[j - 1]);
    return v[j - 1] + a * (v[j] - v[j - 1]);
  }

}    // namespace

double WallRecord::shortening_at(int64_t s) const
{
  return interp(*this, shortening, s);
}
double WallRecord::wall_at(int64_t s) const
{
  return interp(*this, wall_x, s);
}

int64_t WallRecord::step_at_shortening(double f) const
{
  size_t best = 0;
  for (size_t i = 1; i < step.size(); ++i)
    if (std::abs(shortening[i] - f) < std::abs(shortening[best] - f)) best = i;
  return step.empty() ? 0 : step[best];
}

WallRecord read_wall_record(const std::string &path, size_t max_line_bytes)
{
  std::ifstream in(path);
  if (!in) throw InputError("cannot read the wall record " + path);
  WallRecord w;
  std::string line;
  int cstep = -1, cwall = -1, cshort = -1, ncol = 0;
  int64_t lineno = 0;
  std::vector<std::string> tok;
  while (std::getline(in, line)) {
    ++lineno;
    std::string where = path + ":" + std::to_string(lineno);
    if (line.size() > max_line_bytes)
      throw InputError(where + ": line longer than --max-line-bytes " +
                       std::to_string(max_line_bytes));
    std::istringstream ss(line);
    tok.clear();
    for (std::string t; ss >> t;) tok.push_back(t);
    if (tok.empty()) continue;
    if (tok[0][0] == '#') {
      if (cstep >= 0) continue;    // a later comment
      if (tok[0] == "#")
        tok.erase(tok.begin());
      else
        tok[0].erase(0, 1);
      for (int i = 0; i < static_cast<int>(tok.size()); ++i) {
        if (tok[i] == "step") cstep = i;
        if (tok[i] == "wall_x") cwall = i;
        if (tok[i] == "shortening") cshort = i;
      }
      ncol = static_cast<int>(tok.size());
      if (cstep < 0 || cwall < 0 || cshort < 0)
        throw InputError(where +
                         ": the header must name the columns step, wall_x and shortening "
                         "(as inputs/sandbox/in.sandbox writes sandbox.txt)");
      continue;
    }
    if (cstep < 0)
      throw InputError(where + ": data before the '# step ... wall_x ... shortening' header line");
    if (static_cast<int>(tok.size()) < ncol)
      throw InputError(where + ": " + std::to_string(tok.size()) + " values, the header names " +
                       std::to_string(ncol));
    auto num = [&](int c, const char *name) {
      char *end = nullptr;
      double v = std::strtod(tok[c].c_str(), &end);
      if (end == tok[c].c_str() || *end != '\0' || !std::isfinite(v))
        throw InputError(where + ": bad " + name + " '" + tok[c] + "'");
      return v;
    };
    double s = num(cstep, "step");
    if (!(s >= -9.2e18 && s <= 9.2e18) || s != std::floor(s))
      throw InputError(where + ": bad step '" + tok[cstep] + "'");
    int64_t si = static_cast<int64_t>(s);
    if (!w.step.empty() && si <= w.step.back())
      throw InputError(where + ": step " + tok[cstep] + " does not increase");
    w.step.push_back(si);
    w.wall_x.push_back(num(cwall, "wall_x"));
    w.shortening.push_back(num(cshort, "shortening"));
  }
  if (w.step.empty()) throw InputError("the wall record " + path + " has no rows");
  return w;
}

}    // namespace bga
