// SPDX-License-Identifier: GPL-2.0-only
// bondgran-analyze: command-line front end. Each command is parsed into its Options
// (parse_*_options) and run (run_*); InputError maps to exit 1, UsageError to exit 2.
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "cli/events_command.h"
#include "cli/faults_command.h"
#include "cli/fractures_command.h"
#include "cli/strain_command.h"
#include "core/errors.h"
#include "output/plot.h"

namespace {

const char *kUsage =
    "usage: bondgran-analyze <command> [options] ...\n"
    "\n"
    "commands:\n"
    "  strain [--increment | --cumulative] [--2d] [--exclude-types LIST] --out DIR DUMP...\n"
    "         Delaunay strain between dump frames (run 'bondgran-analyze strain --help')\n"
    "  fractures [--interval STEPS] --out DIR FILE\n"
    "         bond-break (fracture) statistics\n"
    "  faults --strain DIR [--fractures FILE] --out DIR\n"
    "         fault detection from strain (and fractures)\n"
    "  events [--record FILE --column NAME] [--faults FILE] --out DIR CATALOGUE\n"
    "         acoustic-emission events: magnitude-frequency, b-values, rates, maps\n"
    "\n"
    "global options (anywhere on the line):\n"
    "  --no-plots   do not run the matplotlib scripts\n"
    "  --help, -h   this text;  --version   print the version\n"
    "exit status: 0 success, 1 bad input, 2 bad usage\n";

// parse, then --help or run
template <class Options>
int run_command(Options (*parse)(int, char **), int (*run)(const Options &), const char *usage,
                int argc, char **argv)
{
  const Options opt = parse(argc, argv);
  if (opt.help) {
    std::fputs(usage, stdout);
    return 0;
  }
  return run(opt);
}

int strain_main(int argc, char **argv)
{
  return run_command(bga::parse_strain_options, bga::run_strain, bga::kStrainUsage, argc, argv);
}
int fractures_main(int argc, char **argv)
{
  return run_command(bga::parse_fractures_options, bga::run_fractures, bga::kFracturesUsage, argc,
                     argv);
}
int faults_main(int argc, char **argv)
{
  return run_command(bga::parse_faults_options, bga::run_faults, bga::kFaultsUsage, argc, argv);
}

int events_main(int argc, char **argv)
{
  return run_command(bga::parse_events_options, bga::run_events, bga::kEventsUsage, argc, argv);
}

}    // namespace

int main(int argc, char **argv)
{
  // --no-plots is global: strip it so every subcommand sees the same arguments.
  std::vector<char *> args;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && std::strcmp(argv[i], "--no-plots") == 0) {
      bga::set_plots_enabled(false);
      continue;
    }
    args.push_back(argv[i]);
  }
  args.push_back(nullptr);
  int n = static_cast<int>(args.size()) - 1;
  if (n < 2) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  std::string sub = args[1];
  if (sub == "--help" || sub == "-h" || sub == "help") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (sub == "--version") {
    std::printf("bondgran-analyze %s\n", BGA_VERSION);
    return 0;
  }
  int (*fn)(int, char **) = nullptr;
  if (sub == "strain")
    fn = strain_main;
  else if (sub == "fractures")
    fn = fractures_main;
  else if (sub == "faults")
    fn = faults_main;
  else if (sub == "events")
    fn = events_main;
  if (!fn) {
    std::fprintf(stderr, "bondgran-analyze: unknown command '%s'\n\n%s", sub.c_str(), kUsage);
    return 2;
  }
  try {
    return fn(n - 1, args.data() + 1);
  } catch (const bga::UsageError &e) {
    std::fprintf(stderr, "bondgran-analyze %s: %s\n(run 'bondgran-analyze %s --help')\n",
                 sub.c_str(), e.what(), sub.c_str());
    return 2;
  } catch (const bga::InputError &e) {
    std::fprintf(stderr, "bondgran-analyze %s: error: %s\n", sub.c_str(), e.what());
    return 1;
  } catch (const std::bad_alloc &) {
    std::fprintf(stderr, "bondgran-analyze %s: error: out of memory\n", sub.c_str());
    return 1;
  } catch (const std::exception &e) {
    std::fprintf(stderr, "bondgran-analyze %s: error: %s\n", sub.c_str(), e.what());
    return 1;
  }
}
