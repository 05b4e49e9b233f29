// SPDX-License-Identifier: GPL-2.0-only
#include "io/event_catalogue.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/errors.h"
#include "core/parse.h"

namespace bga {

namespace {

  std::vector<std::string> split_ws(const std::string &line)
  {
    std::vector<std::string> tok;
    std::istringstream ss(line);
    for (std::string t; ss >> t;) tok.push_back(t);
    return tok;
  }

  std::vector<std::string> split_csv(const std::string &line)
  {
    std::vector<std::string> tok;
    std::string cur;
    for (char c : line) {
      if (c == ',') {
        tok.push_back(cur);
        cur.clear();
      } else if (c != '\r' && c != '\n') {
        cur += c;
      }
    }
    tok.push_back(cur);
    return tok;
  }

  int column_of(const std::vector<std::string> &names, const std::string &n)
  {
    auto it = std::find(names.begin(), names.end(), n);
    return it == names.end() ? -1 : static_cast<int>(it - names.begin());
  }

  double number(const std::string &where, const std::string &name, const std::string &s)
  {
    double v;
    if (!to_finite_double(s, v)) throw InputError(where + ": bad " + name + " '" + s + "'");
    return v;
  }

  int64_t integer(const std::string &where, const std::string &name, const std::string &s)
  {
    int64_t v;
    if (!to_int64(s, v)) throw InputError(where + ": bad " + name + " '" + s + "'");
    return v;
  }

  void check_length(const std::string &where, const std::string &line, size_t max_line)
  {
    if (line.size() > max_line)
      throw InputError(where + ": line longer than --max-line-bytes " + std::to_string(max_line));
  }

}    // namespace

std::vector<AEEvent> read_event_catalogue(const std::string &path, CatalogueInfo *info,
                                          size_t max_line)
{
  std::ifstream in(path);
  if (!in) throw InputError("cannot read the event catalogue " + path);
  static const char *const need[] = {"step", "time",     "x",       "y",     "z",   "Mw",
                                     "M0",   "Mxx",      "Myy",     "Mzz",   "Mxy", "Mxz",
                                     "Myz",  "nbreaks",  "tensile", "shear", "iso", "dc",
                                     "clvd", "duration", "closed"};
  constexpr int NNEED = sizeof(need) / sizeof(need[0]);
  int col[NNEED];
  bool have_cols = false;
  size_t ncols = 0;
  CatalogueInfo local;
  std::vector<AEEvent> ev;
  std::string line;
  int64_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string where = path + ":" + std::to_string(lineno);
    check_length(where, line, max_line);
    if (line.empty()) continue;
    if (line[0] == '#') {
      const std::string tag = "# columns:";
      if (line.compare(0, tag.size(), tag) == 0) {
        const std::vector<std::string> names = split_ws(line.substr(tag.size()));
        for (int k = 0; k < NNEED; k++) {
          col[k] = column_of(names, need[k]);
          if (col[k] < 0)
            throw InputError(where + ": the columns line does not name '" + need[k] +
                             "' (not a bondgran/fracture event catalogue?)");
        }
        ncols = names.size();
        have_cols = true;
        local.blocks++;
      } else if (local.units.empty()) {
        const size_t u = line.find("units ");
        if (u != std::string::npos) local.units = split_ws(line.substr(u + 6)).front();
      }
      continue;
    }
    const std::vector<std::string> tok = split_ws(line);
    if (tok.empty()) continue;
    if (!have_cols) throw InputError(where + ": event line before the '# columns:' header line");
    if (tok.size() < ncols)
      throw InputError(where + ": " + std::to_string(tok.size()) + " values, the header names " +
                       std::to_string(ncols));
    AEEvent e;
    auto d = [&](int k) {
      return number(where, need[k], tok[col[k]]);
    };
    e.step = integer(where, "step", tok[col[0]]);
    e.time = d(1);
    e.x = d(2);
    e.y = d(3);
    e.z = d(4);
    e.mw = d(5);
    e.m0 = d(6);
    for (int k = 0; k < 6; k++) e.m[k] = d(7 + k);
    e.nbreaks = integer(where, "nbreaks", tok[col[13]]);
    e.tensile = d(14);
    e.shear = d(15);
    e.iso = d(16);
    e.dc = d(17);
    e.clvd = d(18);
    e.duration = d(19);
    e.closed = integer(where, "closed", tok[col[20]]);
    if (e.nbreaks < 1) throw InputError(where + ": nbreaks must be >= 1");
    if (e.m0 < 0) throw InputError(where + ": negative M0");
    ev.push_back(e);
  }
  if (!have_cols)
    throw InputError(path + ": no '# columns:' header line (not an event catalogue?)");
  std::stable_sort(ev.begin(), ev.end(), [](const AEEvent &a, const AEEvent &b) {
    return a.step < b.step;
  });
  if (info) *info = local;
  return ev;
}

double StepSeries::at(int64_t s) const
{
  if (step.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (s <= step.front()) return value.front();
  if (s >= step.back()) return value.back();
  const size_t j = std::upper_bound(step.begin(), step.end(), s) - step.begin();
  const double a =
      static_cast<double>(s - step[j - 1]) / static_cast<double>(step[j] - step[j - 1]);
  return value[j - 1] + a * (value[j] - value[j - 1]);
}

StepSeries read_step_series(const std::string &path, const std::string &column, size_t max_line)
{
  std::ifstream in(path);
  if (!in) throw InputError("cannot read the record file " + path);
  StepSeries s;
  s.name = column;
  int cstep = -1, cval = -1;
  size_t ncol = 0;
  std::string line;
  int64_t lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string where = path + ":" + std::to_string(lineno);
    check_length(where, line, max_line);
    std::vector<std::string> tok = split_ws(line);
    if (tok.empty()) continue;
    if (tok[0][0] == '#') {
      if (tok[0] == "#")
        tok.erase(tok.begin());
      else
        tok[0].erase(0, 1);
      if (!tok.empty() && tok[0] == "step") {
        cstep = 0;
        cval = column_of(tok, column);
        if (cval < 0) throw InputError(where + ": the header names no column '" + column + "'");
        ncol = tok.size();
      }
      continue;
    }
    if (cstep < 0) throw InputError(where + ": data before the '# step ...' header line");
    if (tok.size() < ncol)
      throw InputError(where + ": " + std::to_string(tok.size()) + " values, the header names " +
                       std::to_string(ncol));
    const int64_t st = integer(where, "step", tok[cstep]);
    const double v = number(where, column, tok[cval]);
    while (!s.step.empty() && st <= s.step.back()) {
      s.step.pop_back();
      s.value.pop_back();
    }
    s.step.push_back(st);
    s.value.push_back(v);
  }
  if (s.step.empty()) throw InputError("the record file " + path + " has no rows");
  return s;
}

std::vector<FaultSegment> read_fault_segments(const std::string &path, size_t max_line)
{
  std::ifstream in(path);
  if (!in) throw InputError("cannot read the fault table " + path);
  std::string line;
  int64_t lineno = 0;
  std::vector<std::string> names;
  int c[6];
  static const char *const need[] = {"step", "fault", "x_floor", "z_floor", "x_tip", "z_tip"};
  std::vector<FaultSegment> out;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string where = path + ":" + std::to_string(lineno);
    check_length(where, line, max_line);
    if (line.empty()) continue;
    const std::vector<std::string> tok = split_csv(line);
    if (names.empty()) {
      names = tok;
      for (int k = 0; k < 6; k++) {
        c[k] = column_of(names, need[k]);
        if (c[k] < 0)
          throw InputError(where + ": no column '" + need[k] +
                           "' (faults.csv of bondgran-analyze faults?)");
      }
      continue;
    }
    if (tok.size() < names.size())
      throw InputError(where + ": " + std::to_string(tok.size()) + " values, the header names " +
                       std::to_string(names.size()));
    FaultSegment f;
    f.step = integer(where, "step", tok[c[0]]);
    f.fault = tok[c[1]];
    f.x0 = number(where, "x_floor", tok[c[2]]);
    f.z0 = number(where, "z_floor", tok[c[3]]);
    f.x1 = number(where, "x_tip", tok[c[4]]);
    f.z1 = number(where, "z_tip", tok[c[5]]);
    out.push_back(f);
  }
  return out;
}

}    // namespace bga
