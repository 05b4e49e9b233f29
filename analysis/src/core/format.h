// SPDX-License-Identifier: GPL-2.0-only
// Number formatting shared by the CSV and text outputs and the error messages.
#pragma once
#include <string>

namespace bga {

// %.10g, "nan" for NaN (the number format of every CSV file of bondgran-analyze).
std::string csv_num(double v);

}    // namespace bga
