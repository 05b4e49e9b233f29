// SPDX-License-Identifier: GPL-2.0-only
#include "output/files.h"

#include <filesystem>
#include <system_error>

#include "core/errors.h"

namespace bga {

void make_output_dir(const std::string &dir)
{
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InputError("cannot create output directory " + dir + (ec ? ": " + ec.message() : ""));
}

std::ofstream open_output(const std::string &path)
{
  std::ofstream o(path);
  if (!o) throw InputError("cannot write " + path);
  return o;
}

}    // namespace bga
