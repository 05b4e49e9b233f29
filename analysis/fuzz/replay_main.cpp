// SPDX-License-Identifier: GPL-2.0-only
// Plain driver for the fuzz harness: feeds every file (directories are walked) to
// LLVMFuzzerTestOneInput. Used by ctest on the seed corpus and to replay crashes with gcc.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void run_file(const std::filesystem::path &p)
{
  std::ifstream in(p, std::ios::binary);
  std::vector<char> buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t *>(buf.data()), buf.size());
}

int main(int argc, char **argv)
{
  size_t n = 0;
  for (int i = 1; i < argc; ++i) {
    std::filesystem::path p(argv[i]);
    if (std::filesystem::is_directory(p)) {
      for (const auto &e : std::filesystem::recursive_directory_iterator(p))
        if (e.is_regular_file()) {
          run_file(e.path());
          ++n;
        }
    } else {
      run_file(p);
      ++n;
    }
  }
  std::printf("replayed %zu inputs without crash\n", n);
  return n > 0 ? 0 : 1;
}
