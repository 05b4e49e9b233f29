// SPDX-License-Identifier: GPL-2.0-only
// Command-line reading shared by the commands: each command walks its arguments once,
// in its parse_*_options function, with an ArgReader, and fills its Options struct.
// Every error is a UsageError (exit status 2) naming the option.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace bga {

class ArgReader {
 public:
  // argv[0] is the command name (skipped).
  ArgReader(int argc, char **argv) : argc_(argc), argv_(argv) {}
  // Moves to the next argument; false after the last one.
  bool next();
  // The current argument.
  const std::string &arg() const { return arg_; }
  // The current argument is an option ("-x", "--x"; "-" alone is not).
  bool is_option() const { return arg_.size() > 1 && arg_[0] == '-'; }
  // Consumes the argument after the current option: "OPT needs a value" if none.
  std::string value();
  // value() as a finite number ("OPT: not a number: 'V'") or an int64 ("OPT: not an
  // integer: 'V'").
  double number();
  int64_t integer();
  // "unknown option OPT".
  [[noreturn]] void unknown_option() const;

 private:
  int argc_;
  char **argv_;
  int i_ = 0;
  std::string arg_;
};

// The value of option `opt` as a finite number / an int64 (UsageError as above).
double option_double(const std::string &opt, const std::string &value);
int64_t option_int(const std::string &opt, const std::string &value);

// Items of a comma-separated list ("3,4"); empty items are dropped.
std::vector<std::string> split_list(const std::string &s);

}    // namespace bga
