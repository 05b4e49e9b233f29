// SPDX-License-Identifier: GPL-2.0-only
#include "core/format.h"

#include <cmath>
#include <cstdio>

namespace bga {

std::string csv_num(double v)
{
  if (std::isnan(v)) return "nan";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

}    // namespace bga
