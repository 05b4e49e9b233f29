// SPDX-License-Identifier: GPL-2.0-only
// libFuzzer harness for the dump reader: the input bytes are written to a temporary
// file whose suffix (text, .gz or .bin) is chosen by the first byte, then read to the end.
// Any InputError is an expected outcome; anything else (crash, other exception, ASan
// report, hang) is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/errors.h"
#include "io/dump_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  static const char *kSuffix[3] = {".txt", ".gz", ".bin"};
  int kind = size > 0 ? data[0] % 3 : 0;
  const uint8_t *body = size > 0 ? data + 1 : data;
  size_t nbody = size > 0 ? size - 1 : 0;
  char tmpl[] = "/tmp/bga_fuzz_XXXXXX";
  int fd = mkstemp(tmpl);
  if (fd < 0) return 0;
  std::string path = std::string(tmpl) + kSuffix[kind];
  size_t off = 0;
  while (off < nbody) {
    ssize_t w = write(fd, body + off, nbody - off);
    if (w <= 0) break;
    off += static_cast<size_t>(w);
  }
  close(fd);
  std::rename(tmpl, path.c_str());
  try {
    bga::DumpReader r({path}, true);
    bga::Frame f;
    int frames = 0;
    while (r.next(f) && frames < 64) {
      ++frames;
      if (f.col("x") >= 0 || f.col("xs") >= 0 || f.col("xu") >= 0 || f.col("xsu") >= 0) {
        try {
          auto p = f.positions();
          (void) p;
        } catch (const bga::InputError &) {
        }
      }
    }
  } catch (const bga::InputError &) {
  }
  std::remove(path.c_str());
  return 0;
}
