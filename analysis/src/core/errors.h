// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze: exception types mapped to exit codes by the front end.
#pragma once
#include <stdexcept>
#include <string>

namespace bga {

// Bad input data (malformed dump, missing column, inconsistent ids...): exit status 1.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bad command line (unknown option, missing argument...): exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}    // namespace bga
