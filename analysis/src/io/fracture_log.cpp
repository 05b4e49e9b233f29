// SPDX-License-Identifier: GPL-2.0-only
// Reader of bondgran/fracture event files. See fracture_log.h.
#include "io/fracture_log.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <sstream>
#include <tuple>

#include "core/errors.h"
#include "core/parse.h"

namespace bga {

namespace {

  bool event_less(const FractureEvent &a, const FractureEvent &b)
  {
    return std::tie(a.step, a.id1, a.id2) < std::tie(b.step, b.id1, b.id2);
  }

  // std::getline with a cap: false at the end of input; too_long set (and the rest of
  // the line left unread) when the line exceeds max bytes.
  bool getline_capped(std::istream &in, std::string &line, size_t max, bool &too_long)
  {
    line.clear();
    too_long = false;
    std::streambuf *sb = in.rdbuf();
    if (!sb) return false;
    for (;;) {
      int c = sb->sbumpc();
      if (c == std::char_traits<char>::eof()) {
        in.setstate(std::ios::eofbit);
        return !line.empty();
      }
      if (c == '\n') return true;
      if (line.size() >= max) {
        too_long = true;
        return true;
      }
      line.push_back(static_cast<char>(c));
    }
  }

}    // namespace

std::vector<FractureEvent> parse_fractures(std::istream &in, const std::string &name,
                                           FractureReadInfo *info, size_t max_line_bytes)
{
  FractureReadInfo local;
  FractureReadInfo &inf = info ? *info : local;
  inf = FractureReadInfo{};
  std::vector<FractureEvent> out;
  std::string line;
  int64_t lineno = 0;
  bool new_block = false;    // a header was seen and no event has followed yet
  int64_t last_step = std::numeric_limits<int64_t>::min();
  bool too_long = false;
  while (getline_capped(in, line, max_line_bytes, too_long)) {
    ++lineno;
    if (too_long)
      throw InputError(name + ":" + std::to_string(lineno) + ": line longer than " +
                       std::to_string(max_line_bytes) +
                       " bytes (corrupt file? raise the limit with --max-line-bytes)");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    size_t p = line.find_first_not_of(" \t");
    if (p == std::string::npos) continue;
    if (line[p] == '#') {
      if (line.find("columns:", p) != std::string::npos) {
        ++inf.header_blocks;
        new_block = true;
      }
      continue;
    }
    std::istringstream ss(line);
    std::vector<std::string> f;
    std::string tok;
    while (ss >> tok) f.push_back(tok);
    auto fail = [&](const std::string &why) {
      throw InputError(name + ":" + std::to_string(lineno) + ": " + why);
    };
    if (f.size() != 15)
      fail("expected 15 fields (step time id1 id2 mode x y z nx ny nz fn fs d0 energy), got " +
           std::to_string(f.size()));
    FractureEvent e;
    int64_t mode = 0;
    if (!to_int64(f[0], e.step)) fail("step is not an integer: '" + f[0] + "'");
    if (!to_int64(f[2], e.id1)) fail("id1 is not an integer: '" + f[2] + "'");
    if (!to_int64(f[3], e.id2)) fail("id2 is not an integer: '" + f[3] + "'");
    if (!to_int64(f[4], mode)) fail("mode is not an integer: '" + f[4] + "'");
    if (mode != 1 && mode != 2) fail("mode must be 1 (tensile) or 2 (shear), got " + f[4]);
    e.mode = static_cast<int>(mode);
    double *dst[] = {&e.time, &e.x,  &e.y,  &e.z,  &e.nx,    &e.ny,
                     &e.nz,   &e.fn, &e.fs, &e.d0, &e.energy};
    const int idx[] = {1, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14};
    const char *nm[] = {"time", "x", "y", "z", "nx", "ny", "nz", "fn", "fs", "d0", "energy"};
    for (int k = 0; k < 11; ++k)
      if (!to_finite_double(f[idx[k]], *dst[k]))
        fail(std::string(nm[k]) + " is not a finite number: '" + f[idx[k]] + "'");
    if (new_block && e.step <= last_step && !out.empty()) {
      // restart from an earlier point: the new block supersedes the tail
      auto keep_end = std::remove_if(out.begin(), out.end(), [&](const FractureEvent &o) {
        return o.step >= e.step;
      });
      inf.superseded += static_cast<int64_t>(out.end() - keep_end);
      out.erase(keep_end, out.end());
    }
    new_block = false;
    last_step = e.step;
    out.push_back(e);
  }
  if (in.bad()) throw InputError(name + ": read error");
  std::stable_sort(out.begin(), out.end(), event_less);
  return out;
}

std::vector<FractureEvent> read_fractures(const std::string &path, FractureReadInfo *info,
                                          size_t max_line_bytes)
{
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("cannot open fracture file " + path + ": is a directory");
  std::ifstream in(path);
  if (!in) throw InputError("cannot open fracture file " + path + ": " + std::strerror(errno));
  return parse_fractures(in, path, info, max_line_bytes);
}

}    // namespace bga
