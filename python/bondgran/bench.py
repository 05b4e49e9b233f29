# BONDGRAN - bonded-granular rock mechanics for LAMMPS
# SPDX-License-Identifier: GPL-2.0-only
"""What the benchmark scripts (bench/) share: what they record next to their
results (the machine, the source tree's commit, the LAMMPS version), the metric
tables (metric,value,unit,target,command) of bench/results, and the benchmark
packing of bench/pair/packing.lmp."""
import csv
import os
import platform
import re
import subprocess

from . import paths, run

__all__ = ["cpu_model", "machine", "source_commit", "lammps_version", "METRIC_FIELDS",
           "update_metrics", "packing_restart"]

METRIC_FIELDS = ["metric", "value", "unit", "target", "command"]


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


def machine():
    """"Linux 6.1.0, <CPU model>, 2 cores"."""
    return f"{platform.system()} {platform.release()}, {cpu_model() or '?'}, {os.cpu_count()} cores"


def source_commit(root=None):
    """(short HEAD commit, whether src/ has tracked changes) of the tree at root
    (default: bondgran.paths.source())."""
    root = root or paths.source()

    def git(*args):
        try:
            return subprocess.run(["git", "-C", root] + list(args), capture_output=True,
                                  text=True).stdout.strip()
        except OSError:
            return ""
    return (git("rev-parse", "--short", "HEAD"),
            bool(git("status", "--porcelain", "--untracked-files=no", "--", "src")))


def lammps_version(lmp=None):
    """The version line of `lmp -h` (default: bondgran.paths.lmp()), "?" if unknown."""
    p = subprocess.run([lmp or paths.lmp(), "-h"], capture_output=True, text=True)
    m = re.search(r"Large-scale Atomic/Molecular Massively Parallel Simulator - (.*)", p.stdout)
    return m.group(1).strip() if m else "?"


def update_metrics(path, rows):
    """Merge rows ({metric, value, unit, target, command}) into the metric table at
    path: a row of the same metric is replaced where it stands, new metrics are
    appended in the order given, the others are kept."""
    old = []
    if os.path.exists(path):
        with open(path, newline="") as f:
            old = list(csv.DictReader(f))
    new = {r["metric"]: r for r in rows}
    out = [new.pop(r["metric"]) if r["metric"] in new else r for r in old]
    out += [r for r in rows if r["metric"] in new]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=METRIC_FIELDS)
        w.writeheader()
        for r in out:
            w.writerow({h: r.get(h, "") for h in METRIC_FIELDS})


def packing_restart(n):
    """The restart file of the benchmark packing (bench/pair/packing.lmp: n bonded-size
    spheres, jammed, periodic), BUILD/bench-pair/packing-N.restart, made on first use."""
    work = paths.build("bench-pair")
    restart = os.path.join(work, f"packing-{n}.restart")
    if not os.path.exists(restart):
        os.makedirs(work, exist_ok=True)
        r = run.run(paths.source("bench", "pair", "packing.lmp"), cwd=work, variables={"N": n},
                    screen=False)
        if r.rc != 0:
            raise RuntimeError("bench/pair/packing.lmp failed:\n" + r.log[-3000:])
        os.rename(os.path.join(work, "packing.restart"), restart)
    return restart
