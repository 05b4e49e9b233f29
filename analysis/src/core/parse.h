// SPDX-License-Identifier: GPL-2.0-only
// Whole-string number parsing (strtoll / strtod): the fields of the fracture log and
// the values of command-line options.
#pragma once
#include <cstdint>
#include <string>

namespace bga {

// s is a decimal integer in the int64 range (leading blanks allowed, nothing after).
bool to_int64(const std::string &s, int64_t &v);
// s is a finite number (strtod syntax, nothing after).
bool to_finite_double(const std::string &s, double &v);

}    // namespace bga
