// SPDX-License-Identifier: GPL-2.0-only
#include "io/dump_writer.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <thread>

#include "core/errors.h"
#include "core/file_ptr.h"

namespace bga {

void write_text_dump(const std::string &path, int64_t step, const Box &box,
                     const std::vector<int64_t> &ids, const std::vector<DumpColumn> &cols,
                     int threads)
{
  FilePtr fp(std::fopen(path.c_str(), "wb"));
  if (!fp) throw InputError("cannot write " + path + ": " + std::strerror(errno));
  std::FILE *f = fp.get();
  std::string h = "ITEM: TIMESTEP\n" + std::to_string(step) + "\nITEM: NUMBER OF ATOMS\n" +
      std::to_string(ids.size()) + "\nITEM: BOX BOUNDS";
  char tmp[256];
  if (box.triclinic) h += " xy xz yz";
  for (int k = 0; k < 3; ++k)
    h += " " + (box.bflags[k].empty() ? std::string("pp") : box.bflags[k]);
  h += "\n";
  if (box.triclinic) {
    double xy = box.xy, xz = box.xz, yz = box.yz;
    double xlo = box.lo[0] + std::min({0.0, xy, xz, xy + xz}),
           xhi = box.hi[0] + std::max({0.0, xy, xz, xy + xz});
    double ylo = box.lo[1] + std::min(0.0, yz), yhi = box.hi[1] + std::max(0.0, yz);
    std::snprintf(tmp, sizeof tmp, "%.16g %.16g %.16g\n%.16g %.16g %.16g\n%.16g %.16g %.16g\n", xlo,
                  xhi, xy, ylo, yhi, xz, box.lo[2], box.hi[2], yz);
  } else {
    std::snprintf(tmp, sizeof tmp, "%.16g %.16g\n%.16g %.16g\n%.16g %.16g\n", box.lo[0], box.hi[0],
                  box.lo[1], box.hi[1], box.lo[2], box.hi[2]);
  }
  h += tmp;
  h += "ITEM: ATOMS id";
  for (const auto &c : cols) h += " " + c.name;
  h += "\n";
  bool ok = std::fwrite(h.data(), 1, h.size(), f) == h.size();
  const size_t row_max = 32 * (cols.size() + 1) + 2;
  // one block of rows into buf (sized for the worst case)
  struct Buf {
    std::vector<char> data;
    size_t len = 0;
  };
  auto format = [&](size_t r0, size_t r1, Buf &b) {
    std::vector<char> &buf = b.data;
    if (buf.size() < (r1 - r0) * row_max) buf.resize((r1 - r0) * row_max);
    char *p = buf.data();
    char *e = buf.data() + buf.size();
    for (size_t i = r0; i < r1; ++i) {
      p = std::to_chars(p, e, ids[i]).ptr;
      for (const auto &c : cols) {
        *p++ = ' ';
        double v = c.data[i * c.stride];
        if (c.integer && std::fabs(v) < 9e18)
          p = std::to_chars(p, e, static_cast<int64_t>(std::llround(v))).ptr;
        else
          p = std::to_chars(p, e, v, std::chars_format::general, c.digits).ptr;
      }
      *p++ = '\n';
    }
    b.len = static_cast<size_t>(p - buf.data());
  };
  const size_t nrows = ids.size(), block = 8192;
  const size_t nt = static_cast<size_t>(std::max(1, threads));
  std::vector<Buf> bufs(nt);
  // rounds of nt consecutive blocks: formatted in parallel, then written in order
  for (size_t r = 0; r < nrows && ok; r += nt * block) {
    std::vector<std::thread> th;
    for (size_t k = 1; k < nt && r + k * block < nrows; ++k)
      th.emplace_back(format, r + k * block, std::min(nrows, r + (k + 1) * block),
                      std::ref(bufs[k]));
    format(r, std::min(nrows, r + block), bufs[0]);
    for (auto &t : th) t.join();
    for (size_t k = 0; k < nt && r + k * block < nrows && ok; ++k)
      ok = std::fwrite(bufs[k].data.data(), 1, bufs[k].len, f) == bufs[k].len;
  }
  ok = (std::fclose(fp.release()) == 0) && ok;
  if (!ok) throw InputError("error writing " + path + ": " + std::strerror(errno));
}

}    // namespace bga
