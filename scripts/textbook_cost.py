#!/usr/bin/python3
"""Cost per sample of UCT, GBOP and AAGS on the textbook environments: runs
bench/textbook_bench.cpp once (all planners in the same process, interleaved by Google
Benchmark's order) and prints, per environment and budget, the median CPU time per sample of
each planner and the ratios GBOP / UCT and AAGS / UCT of those medians (docs/BENCHMARKS.md
"Cost per sample", "Small models").

    /usr/bin/python3 scripts/textbook_cost.py build/bench/textbook_bench [--repetitions 5] [--json OUT]
"""
import argparse
import json
import subprocess
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("bench")
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--filter", default=".")
    parser.add_argument("--json", help="also write the benchmark's own JSON output here")
    args = parser.parse_args()
    out = subprocess.run([args.bench, f"--benchmark_repetitions={args.repetitions}",
                          "--benchmark_report_aggregates_only=true", "--benchmark_format=json",
                          f"--benchmark_filter={args.filter}"], check=True, capture_output=True, text=True).stdout
    if args.json:
        with open(args.json, "w") as f:
            f.write(out)
    rows = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        planner = b["run_name"].split("/")[0].removeprefix("BM_")
        budget = int(b["run_name"].split("budget:")[1].split("/")[0])
        rows.setdefault((b["label"], budget), {})[planner] = b
    print(f"{'env':10} {'budget':>6} {'UCT µs':>8} {'GBOP µs':>8} {'AAGS µs':>8} {'GBOP/UCT':>8} {'AAGS/UCT':>8} "
          f"{'AAGS samples':>12} {'GBOP recomp/sample':>18} {'GBOP kept':>9}")
    for (env, budget), r in rows.items():
        if not {"Uct", "Gbop", "Aags"} <= r.keys():
            continue
        us = {p: r[p]["per_sample"] * 1e6 for p in r}
        print(f"{env:10} {budget:>6} {us['Uct']:8.3f} {us['Gbop']:8.3f} {us['Aags']:8.3f} "
              f"{us['Gbop'] / us['Uct']:8.1f} {us['Aags'] / us['Uct']:8.1f} {int(r['Aags']['samples']):>12} "
              f"{r['Gbop']['recomputations']:>18.1f} {r['Gbop']['problems_kept']:>9.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
