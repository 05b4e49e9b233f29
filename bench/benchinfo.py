# BONDGRAN: what the benchmark scripts record about the machine and the source
# tree next to their results (shared by bench/yade and bench/stability).
# SPDX-License-Identifier: GPL-2.0-only
import subprocess


def cpu_model():
    """The CPU's model name from /proc/cpuinfo ("" if unknown)."""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return ""


def source_commit(root):
    """(short HEAD commit, whether src/ has tracked changes) of the tree at root."""
    def git(*args):
        return subprocess.run(["git", "-C", root] + list(args), capture_output=True,
                              text=True).stdout.strip()
    return (git("rev-parse", "--short", "HEAD"),
            bool(git("status", "--porcelain", "--untracked-files=no", "--", "src")))
