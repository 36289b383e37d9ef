#!/usr/bin/python3
"""Cost per sample against the budget: runs bench/budget_sweep_bench.cpp one configuration
(planner, budget, warm/cold) per process, so that each one's peak RSS is its own, and plots
a log-log figure of the time per sample (docs/BENCHMARKS.md "Cost per sample").

    /usr/bin/python3 scripts/budget_sweep.py build/bench/budget_sweep_bench \
        --json docs/figures/budget_sweep.json --figure docs/figures/budget_sweep.png \
        [--compare OLD.json --compare-label "before"] [--planners Aags,Gbop,Uct]

A process whose resident set exceeds --max-rss-gb (default 6) is killed and its
configuration reported as skipped (the machine is shared). Budgets up to 50 000 are repeated
--repetitions times (each repetition runs as many decisions as fit in Google Benchmark's
minimum time) and the median taken; larger budgets run one repetition of one decision.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

BUDGETS = {"Aags": [500, 5000, 50000, 1000000], "Gbop": [500, 5000, 50000, 1000000],
           "Uct": [500, 5000, 50000, 1000000, 10000000]}


def rss_kb(pid):
    try:
        with open(f"/proc/{pid}/status") as status:
            for line in status:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def run_one(binary, planner, budget, warm, repetitions, max_rss_kb, timeout):
    name = f"^{planner}/{budget}/{1 if warm else 0}/process_time$"
    with tempfile.NamedTemporaryFile(suffix=".json", delete=False) as out:
        out_path = out.name
    args = [binary, f"--benchmark_filter={name}", f"--benchmark_out={out_path}", "--benchmark_out_format=json"]
    if budget <= 50000:
        args += [f"--benchmark_repetitions={repetitions}", "--benchmark_report_aggregates_only=true"]
    else:
        args += ["--benchmark_min_time=0"]  # one timed decision
    process = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    start = time.monotonic()
    peak = 0
    while process.poll() is None:
        peak = max(peak, rss_kb(process.pid))
        if peak > max_rss_kb or time.monotonic() - start > timeout:
            process.kill()
            process.wait()
            os.unlink(out_path)
            why = f"RSS {peak / 1e6:.1f} GB" if peak > max_rss_kb else f"over {timeout} s"
            return {"planner": planner, "budget": budget, "warm": warm, "skipped": why}
        time.sleep(0.2)
    if process.returncode != 0:
        sys.exit(f"{' '.join(args)} failed: {process.stderr.read().decode()}")
    with open(out_path) as f:
        report = json.load(f)
    os.unlink(out_path)
    rows = report["benchmarks"]
    median = [r for r in rows if r.get("aggregate_name") == "median"]
    row = median[0] if median else rows[0]
    return {
        "planner": planner, "budget": budget, "warm": warm,
        "seconds_per_sample": row["seconds_per_sample"],
        "samples": row["samples"], "nodes": row["nodes"], "trajectories": row["trajectories"],
        "empirical_steps": row.get("empirical_steps"),
        "page_faults": row["page_faults"], "max_rss_mb": row["max_rss_mb"],
        "repetitions": repetitions if budget <= 50000 else 1,
    }


def plot(results, figure, compare=None, compare_label="before"):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"Aags": "tab:blue", "Gbop": "tab:green", "Uct": "tab:red"}
    labels = {"Aags": "AAGS", "Gbop": "GBOP", "Uct": "UCT"}
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for source, alpha, suffix in ([(compare, 0.35, f" ({compare_label})")] if compare else []) + [(results, 1.0, "")]:
        for planner in ["Aags", "Gbop", "Uct"]:
            for warm, style in [(True, "-"), (False, "--")]:
                rows = sorted((r for r in source if r["planner"] == planner and r["warm"] == warm
                               and "seconds_per_sample" in r), key=lambda r: r["budget"])
                if not rows:
                    continue
                ax.plot([r["budget"] for r in rows], [r["seconds_per_sample"] * 1e6 for r in rows], style,
                        marker="o", color=colours[planner], alpha=alpha,
                        label=f"{labels[planner]} {'warm' if warm else 'cold'}{suffix}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("budget (generative-model calls per decision)")
    ax.set_ylabel("time per sample (µs, CPU)")
    ax.set_title("Sailing 40×40: cost per sample against the budget")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(figure, dpi=120)


def markdown(results, compare=None, compare_label="before"):
    """The docs table: µs per sample (CPU) per planner and budget, warm and cold, with the
    earlier results beside; the ratio of warm to warm at budget 500; peak RSS; cold page faults."""
    def find(source, planner, budget, warm):
        for r in source or []:
            if r["planner"] == planner and r["budget"] == budget and r["warm"] == warm and "seconds_per_sample" in r:
                return r
        return None
    head = "| planner | budget |"
    if compare:
        head += f" warm, {compare_label} | cold, {compare_label} |"
    head += " warm | cold | warm / warm at 500 | peak RSS | page faults, cold |"
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    names = {"Aags": "AAGS", "Gbop": "GBOP", "Uct": "UCT"}
    for planner in ["Aags", "Gbop", "Uct"]:
        base = find(results, planner, 500, True)
        for budget in sorted({r["budget"] for r in results if r["planner"] == planner}):
            warm, cold = find(results, planner, budget, True), find(results, planner, budget, False)
            cell = lambda r: f"{r['seconds_per_sample'] * 1e6:.2f} µs" if r else "—"
            row = f"| {names[planner]} | {budget:,} |".replace(",", " ")
            if compare:
                row += f" {cell(find(compare, planner, budget, True))} | {cell(find(compare, planner, budget, False))} |"
            ratio = f"{warm['seconds_per_sample'] / base['seconds_per_sample']:.2f}×" if warm and base else "—"
            rss = max((r["max_rss_mb"] for r in (warm, cold) if r), default=None)
            faults = f"{cold['page_faults']:,.0f}".replace(",", " ") if cold else "—"
            row += f" {cell(warm)} | {cell(cold)} | {ratio} | {f'{rss:,.0f} MB'.replace(',', ' ') if rss else '—'} | {faults} |"
            lines.append(row)
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("binary")
    parser.add_argument("--json", required=True, help="results file (written; read back with --plot-only)")
    parser.add_argument("--figure")
    parser.add_argument("--compare", help="an earlier results file drawn faded beside")
    parser.add_argument("--compare-label", default="before")
    parser.add_argument("--planners", default="Aags,Gbop,Uct")
    parser.add_argument("--budgets", help="comma-separated budgets (default: all of the planner's)")
    parser.add_argument("--modes", default="warm,cold")
    parser.add_argument("--repetitions", type=int, default=3)
    parser.add_argument("--max-rss-gb", type=float, default=6.0)
    parser.add_argument("--timeout", type=float, default=900.0, help="seconds per configuration")
    parser.add_argument("--plot-only", action="store_true")
    parser.add_argument("--markdown", action="store_true", help="print the docs table (with --compare beside)")
    parser.add_argument("--resume", action="store_true", help="keep the rows already in --json, run the others")
    args = parser.parse_args()

    if args.plot_only:
        with open(args.json) as f:
            results = json.load(f)
    else:
        results = []
        if args.resume and os.path.exists(args.json):
            with open(args.json) as f:
                results = [r for r in json.load(f) if "seconds_per_sample" in r]
        done = {(r["planner"], r["budget"], r["warm"]) for r in results}
        for planner in args.planners.split(","):
            budgets = [int(b) for b in args.budgets.split(",")] if args.budgets else BUDGETS[planner]
            for budget in budgets:
                for mode in args.modes.split(","):
                    if (planner, budget, mode == "warm") in done:
                        continue
                    row = run_one(args.binary, planner, budget, mode == "warm", args.repetitions,
                                  args.max_rss_gb * 1e6, args.timeout)
                    results.append(row)
                    print(json.dumps(row), flush=True)
                    with open(args.json, "w") as f:
                        json.dump(results, f, indent=1)
    compare_rows = None
    if args.compare:
        with open(args.compare) as f:
            compare_rows = json.load(f)
    if args.markdown:
        print(markdown(results, compare_rows, args.compare_label))
    if args.figure:
        compare = None
        if args.compare:
            with open(args.compare) as f:
                compare = json.load(f)
        plot(results, args.figure, compare, args.compare_label)


if __name__ == "__main__":
    main()
