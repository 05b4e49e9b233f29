// SPDX-License-Identifier: GPL-2.0-only
// Running the matplotlib scripts of analysis/plot/ (BGA_PLOT_DIR).
#pragma once
#include <string>
#include <vector>

namespace bga {

// Runs `/usr/bin/python3 BGA_PLOT_DIR/script args...` (no shell) and returns its exit
// status. Returns 0 without running anything (and prints a note on stderr) when plots
// are disabled (--no-plots, which the front end strips from any command line and turns
// into set_plots_enabled(false), or BGA_NO_PLOTS=1 in the environment) or when
// /usr/bin/python3 cannot import matplotlib.
int run_plot(const std::string &script, const std::vector<std::string> &args);

void set_plots_enabled(bool on);
bool plots_enabled();
// Directory of the plot scripts (BGA_PLOT_DIR, overridable with BGA_PLOT_DIR env var).
std::string plot_dir();

}    // namespace bga
