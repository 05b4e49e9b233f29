// SPDX-License-Identifier: GPL-2.0-only
#include "cli/args.h"

#include "core/errors.h"
#include "core/parse.h"

namespace bga {

bool ArgReader::next()
{
  if (i_ + 1 >= argc_) return false;
  arg_ = argv_[++i_];
  return true;
}

std::string ArgReader::value()
{
  if (i_ + 1 >= argc_) throw UsageError(arg_ + " needs a value");
  return argv_[++i_];
}

double ArgReader::number()
{
  const std::string opt = arg_;
  return option_double(opt, value());
}

int64_t ArgReader::integer()
{
  const std::string opt = arg_;
  return option_int(opt, value());
}

void ArgReader::unknown_option() const
{
  throw UsageError("unknown option " + arg_);
}

double option_double(const std::string &opt, const std::string &value)
{
  double v = 0;
  if (!to_finite_double(value, v)) throw UsageError(opt + ": not a number: '" + value + "'");
  return v;
}

int64_t option_int(const std::string &opt, const std::string &value)
{
  int64_t v = 0;
  if (!to_int64(value, v)) throw UsageError(opt + ": not an integer: '" + value + "'");
  return v;
}

std::vector<std::string> split_list(const std::string &s)
{
  std::vector<std::string> out;
  size_t i = 0;
  while (i <= s.size()) {
    size_t j = s.find(',', i);
    if (j == std::string::npos) j = s.size();
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j + 1;
  }
  return out;
}

}    // namespace bga
