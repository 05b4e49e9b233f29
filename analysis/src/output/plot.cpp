// SPDX-License-Identifier: GPL-2.0-only
#include "output/plot.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

extern char **environ;

namespace bga {

namespace {
  bool g_plots_enabled = true;
  int g_matplotlib = -1;    // -1 unknown, 0 missing, 1 present

  int spawn_wait(const std::vector<std::string> &argv_s)
  {
    std::vector<char *> argv;
    argv.reserve(argv_s.size() + 1);
    for (const auto &s : argv_s) argv.push_back(const_cast<char *>(s.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return 127;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {}
    if (WIFEXITED(status)) return WEXITSTATUS(status);
    return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  }
}    // namespace

void set_plots_enabled(bool on)
{
  g_plots_enabled = on;
}

bool plots_enabled()
{
  const char *e = std::getenv("BGA_NO_PLOTS");
  if (e && *e && std::strcmp(e, "0") != 0) return false;
  return g_plots_enabled;
}

std::string plot_dir()
{
  const char *e = std::getenv("BGA_PLOT_DIR");
  if (e && *e) return e;
  return BGA_PLOT_DIR;
}

int run_plot(const std::string &script, const std::vector<std::string> &args)
{
  if (!plots_enabled()) {
    std::fprintf(stderr, "note: plots disabled, skipping %s\n", script.c_str());
    return 0;
  }
  if (g_matplotlib < 0) {
    g_matplotlib = spawn_wait({"/usr/bin/python3", "-c", "import matplotlib"}) == 0 ? 1 : 0;
  }
  if (g_matplotlib == 0) {
    std::fprintf(stderr, "note: /usr/bin/python3 cannot import matplotlib, skipping %s\n",
                 script.c_str());
    return 0;
  }
  std::vector<std::string> argv{"/usr/bin/python3", plot_dir() + "/" + script};
  argv.insert(argv.end(), args.begin(), args.end());
  int rc = spawn_wait(argv);
  if (rc != 0)
    std::fprintf(stderr, "warning: plot script %s exited with status %d\n", script.c_str(), rc);
  return rc;
}

}    // namespace bga
