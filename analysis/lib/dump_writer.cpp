// SPDX-License-Identifier: GPL-2.0-only
#include "dump_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

#include "errors.h"

namespace bga {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const {
    if (f) std::fclose(f);
  }
};
}  // namespace

void write_text_dump(const std::string& path, int64_t step, const Box& box,
                     const std::vector<int64_t>& ids, const std::vector<DumpColumn>& cols) {
  std::unique_ptr<std::FILE, FileCloser> fp(std::fopen(path.c_str(), "wb"));
  if (!fp) throw InputError("cannot write " + path + ": " + std::strerror(errno));
  std::FILE* f = fp.get();
  std::string h = "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF ATOMS\n" +
                  std::to_string(ids.size()) + "\nITEM: BOX BOUNDS";
  char tmp[256];
  if (box.triclinic) h += " xy xz yz";
  for (int k = 0; k < 3; ++k) h += " " + (box.bflags[k].empty() ? std::string("pp") : box.bflags[k]);
  h += "\n";
  if (box.triclinic) {
    double xy = box.xy, xz = box.xz, yz = box.yz;
    double xlo = box.lo[0] + std::min({0.0, xy, xz, xy + xz}), xhi = box.hi[0] + std::max({0.0, xy, xz, xy + xz});
    double ylo = box.lo[1] + std::min(0.0, yz), yhi = box.hi[1] + std::max(0.0, yz);
    std::snprintf(tmp, sizeof tmp, "%.16g %.16g %.16g\n%.16g %.16g %.16g\n%.16g %.16g %.16g\n", xlo, xhi, xy,
                  ylo, yhi, xz, box.lo[2], box.hi[2], yz);
  } else {
    std::snprintf(tmp, sizeof tmp, "%.16g %.16g\n%.16g %.16g\n%.16g %.16g\n", box.lo[0], box.hi[0], box.lo[1],
                  box.hi[1], box.lo[2], box.hi[2]);
  }
  h += tmp;
  h += "ITEM: ATOMS id";
  for (const auto& c : cols) h += " " + c.name;
  h += "\n";
  bool ok = std::fwrite(h.data(), 1, h.size(), f) == h.size();
  std::vector<char> buf(size_t(1) << 20);
  size_t len = 0;
  const size_t row_max = 32 * (cols.size() + 1) + 2;
  for (size_t i = 0; i < ids.size() && ok; ++i) {
    if (buf.size() - len < row_max) {
      ok = std::fwrite(buf.data(), 1, len, f) == len;
      len = 0;
    }
    char* p = buf.data() + len;
    char* e = buf.data() + buf.size();
    p = std::to_chars(p, e, ids[i]).ptr;
    for (const auto& c : cols) {
      *p++ = ' ';
      double v = c.data[i * c.stride];
      if (c.integer && std::fabs(v) < 9e18) p = std::to_chars(p, e, static_cast<int64_t>(std::llround(v))).ptr;
      else p = std::to_chars(p, e, v, std::chars_format::general, c.digits).ptr;
    }
    *p++ = '\n';
    len = static_cast<size_t>(p - buf.data());
  }
  if (ok && len) ok = std::fwrite(buf.data(), 1, len, f) == len;
  ok = (std::fclose(fp.release()) == 0) && ok;
  if (!ok) throw InputError("error writing " + path + ": " + std::strerror(errno));
}

}  // namespace bga
