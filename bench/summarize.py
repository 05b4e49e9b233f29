#!/usr/bin/python3
# BONDGRAN: collect the headline figures of the benchmark result tables into
# bench/results/summary.csv (metric,value,unit,target,command), one row each.
# Rows already in summary.csv for metrics not listed here are kept.
# SPDX-License-Identifier: GPL-2.0-only
"""Collect the headline figures of the benchmark result tables into
bench/results/summary.csv (metric,value,unit,target,command), one row each; rows
of summary.csv for metrics not listed here are kept. Writes bench/results/MACHINE.md."""
import argparse
import csv
import os
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))
RES = os.path.join(HERE, "results")

# (source table, metric in it, name in the summary)
HEADLINES = [
    ("pair.csv", "pair_cost_ratio_rest", "pair_cost_ratio_vs_gran_hooke_history_rest"),
    ("pair.csv", "pair_cost_ratio_load", "pair_cost_ratio_vs_gran_hooke_history_load"),
    ("pair.csv", "pair_cpu_ratio_rest", "pair_cpu_ratio_vs_gran_hooke_history_rest"),
    ("pair.csv", "pair_cpu_ratio_load", "pair_cpu_ratio_vs_gran_hooke_history_load"),
    ("bpm.csv", "loop_cost_ratio_rest", "cost_ratio_vs_bpm_rotational_rest"),
    ("bpm.csv", "loop_cost_ratio_load", "cost_ratio_vs_bpm_rotational_load"),
    ("fracture.csv", "intact_ratio", "fracture_fix_overhead_no_breaks"),
    ("fracture.csv", "breaking_ratio", "fracture_fix_overhead_breaking"),
    ("analysis.csv", "strain_pair_wall", "analysis_strain_1M_pair_wall"),
    ("analysis.csv", "text_parse_rate_stream", "analysis_text_parse_rate"),
    ("analysis.csv", "strain_pair_cpu", "analysis_strain_1M_pair_cpu"),
    ("analysis.csv", "strain_pair_cpu_ratio", "analysis_strain_1M_pair_cpu_ratio_vs_baseline"),
    ("analysis_issue20.csv", "strain_pair_wall_over_floor", "analysis_strain_1M_pair_wall_over_floor"),
    ("mpi.csv", "sandbox_quick_mpi_speedup_2ranks", "sandbox_quick_mpi_speedup_2ranks"),
    ("mpi.csv", "sandbox_quick_wall_np2", "sandbox_quick_wall_np2"),
    ("mpi.csv", "sandbox_quick_wall_np1", "sandbox_quick_wall_np1"),
    ("mpi_paper.csv", "sandbox_paper_mpi_speedup_2ranks", "sandbox_paper_mpi_speedup_2ranks_3pct"),
    ("features.csv", "feature_cost_softening_keyword_zeta0", "feature_cost_softening_off"),
    ("features.csv", "feature_cost_energy_tally_every_step", "feature_cost_energy_tally_every_step"),
    ("features.csv", "feature_cost_fracture_fix", "feature_cost_fracture_fix"),
    ("walls.csv", "walls_loop_ratio_vs_wall_gran", "sandbox_quick_walls_loop_ratio_vs_wall_gran"),
    ("walls.csv", "walls_modify_ratio_vs_wall_gran", "sandbox_quick_walls_modify_ratio_vs_wall_gran"),
    ("paper.csv", "sandbox_paper_wall_total", "sandbox_paper_wall_total_2ranks"),
    ("paper.csv", "sandbox_paper_wall_shortening", "sandbox_paper_wall_shortening_2ranks"),
    ("pareto.csv", "pareto_triaxial_recommended_err_E", "pareto_triaxial_default_err_E"),
    ("pareto.csv", "pareto_triaxial_recommended_err_qpeak", "pareto_triaxial_default_err_qpeak"),
    ("pareto.csv", "pareto_triaxial_recommended_cost_vs_baseline", "pareto_triaxial_default_cost_vs_baseline"),
    ("pareto.csv", "pareto_triaxial_roundoff_floor_err_E", "pareto_triaxial_roundoff_floor_err_E"),
    ("pareto.csv", "pareto_sandbox_paper_default_err_counts", "pareto_sandbox_paper_settings_err_counts"),
    ("pareto.csv", "pareto_sandbox_paper_default_err_front", "pareto_sandbox_paper_settings_err_front"),
    ("pareto.csv", "pareto_sandbox_paper_default_err_dip", "pareto_sandbox_paper_settings_err_dip"),
    ("pareto.csv", "pareto_sandbox_recommended_dtfrac", "pareto_sandbox_rule_cheapest_dtfrac"),
    ("pareto.csv", "pareto_sandbox_roundoff_floor_err_front", "pareto_sandbox_roundoff_floor_err_front"),
    ("pareto.csv", "pareto_sandbox_quick_default_err_counts", "pareto_sandbox_quick_default_err_counts"),
    ("pareto.csv", "pareto_sandbox_quick_default_err_front", "pareto_sandbox_quick_default_err_front"),
    ("pareto.csv", "pareto_sandbox_roundoff_floor_err_counts", "pareto_sandbox_roundoff_floor_err_counts"),
]


def read(name):
    path = os.path.join(RES, name)
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return {r["metric"]: r for r in csv.DictReader(f)}


def main():
    argparse.ArgumentParser(description=__doc__).parse_args()
    summary_path = os.path.join(RES, "summary.csv")
    old = read("summary.csv")
    produced = {h[2] for h in HEADLINES}
    rows = []
    for table, metric, name in HEADLINES:
        r = read(table).get(metric)
        if r:
            rows.append({"metric": name, "value": r["value"], "unit": r["unit"],
                         "target": r["target"], "command": r["command"]})
    for m, r in old.items():
        if m not in produced:
            rows.append(r)
    with open(summary_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["metric", "value", "unit", "target", "command"])
        w.writeheader()
        w.writerows(rows)
    commit = subprocess.run(["git", "-C", HERE, "rev-parse", "--short", "HEAD"],
                            capture_output=True, text=True).stdout.strip()
    with open(os.path.join(RES, "MACHINE.md"), "w") as f:
        f.write("# Where the benchmark results come from\n\n")
        f.write(f"- summary written {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, "
                f"commit {commit}\n")
        f.write(f"- machine: {os.uname().sysname} {os.uname().release}, {os.cpu_count()} cores "
                "(Debian 12; shared with other jobs while measured: see each table's notes)\n")
    print(f"wrote {summary_path} ({len(rows)} rows)")


if __name__ == "__main__":
    main()
