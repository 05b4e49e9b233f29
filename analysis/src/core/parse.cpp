// SPDX-License-Identifier: GPL-2.0-only
#include "core/parse.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace bga {

bool to_int64(const std::string &s, int64_t &v)
{
  if (s.empty()) return false;
  errno = 0;
  char *end = nullptr;
  long long r = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || *end != '\0') return false;
  v = static_cast<int64_t>(r);
  return true;
}

bool to_finite_double(const std::string &s, double &v)
{
  if (s.empty()) return false;
  errno = 0;
  char *end = nullptr;
  double r = std::strtod(s.c_str(), &end);
  if (errno == ERANGE && std::abs(r) > 1.0) return false;
  if (*end != '\0' || !std::isfinite(r)) return false;
  v = r;
  return true;
}

}    // namespace bga
