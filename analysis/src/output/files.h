// SPDX-License-Identifier: GPL-2.0-only
// Output directory and files of the commands.
#pragma once
#include <fstream>
#include <string>

namespace bga {

// Creates dir (and its parents); InputError "cannot create output directory ..." on failure.
void make_output_dir(const std::string &dir);

// Opens path for writing (a CSV or text result); InputError "cannot write PATH" on failure.
std::ofstream open_output(const std::string &path);

}    // namespace bga
