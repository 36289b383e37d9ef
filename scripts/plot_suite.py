#!/usr/bin/env python3
"""Figures of the truth suite: score and regret against the budget (docs/EXPERIMENTS.md
"Planning quality: the truth suite").

    /usr/bin/python3 scripts/plot_suite.py OUT [--out FIGDIR] [--labels REGEX] [--split-alpha] [--dpi N]

OUT is a directory written by scripts/run_suite.py (its <env>-<mode>/ study directories),
or a single study directory. Writes into OUT/figures/ (or FIGDIR):

* suite_score.png: the mean episode score (J - J_random)/(V* - J_random) against the budget
  (log x), one panel per environment, one line per planner setting (the entry labels without
  " budget=N"), bands the 95% percentile-bootstrap interval of the mean over the trials
  (2 000 resamples, fixed seed); from the studies of mode "episodes".
* suite_regret.png: the first decision's normalised simple regret likewise, from the
  studies of mode "decisions" (those of mode "episodes" where an environment has none),
  as Leurent & Maillard (2020) plot simple regret against the budget.
* suite_summary.csv and suite_summary.md: per metric, setting and budget, the mean over the
  trials in each environment and the mean of those means over the environments (the
  "mean" column, only where every environment has the setting at that budget).
* suite_optimal.png: the share of trials whose first action is optimal (regret 0), likewise.
* with --split-alpha, suite_score_by_alpha.png and suite_regret_by_alpha.png: one row per
  environment, one column per AAGS alpha (UCT and GBOP in every column), for readability.

A figure is written only when some record has its metric. --labels keeps the settings whose
label (without " budget=N") matches the regular expression (re.search).
"""

import argparse
import json
import re
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

BUDGET = re.compile(r" budget=[^ ]+")
ALPHA = re.compile(r" alpha=([^ ]+)")


def fail(message):
    print(f"plot_suite.py: {message}", file=sys.stderr)
    sys.exit(2)


def read_study(directory):
    config = json.loads((directory / "config.json").read_text())
    records = [json.loads(line) for line in (directory / "trials.jsonl").read_text().splitlines() if line.strip()]
    return config, records


def bootstrap(values, rng, resamples=2000):
    values = np.asarray(values, dtype=float)
    if len(values) == 1:
        return values[0], values[0], values[0]
    means = values[rng.integers(0, len(values), size=(resamples, len(values)))].mean(axis=1)
    return values.mean(), np.quantile(means, 0.025), np.quantile(means, 0.975)


def series_of(config, records, metric):
    """setting -> budget -> values of the metric, over the records that have it."""
    budgets = {e["label"]: e["params"].get("budget") for e in config["planners"]}
    planners = {e["label"]: e["planner"] for e in config["planners"]}
    data = {}
    kinds = {}
    for record in records:
        value = record.get(metric)
        if metric == "optimal":  # the share of trials whose first action is optimal (regret 0)
            regret = record.get("regret")
            value = None if not isinstance(regret, (int, float)) else float(regret == 0)
        if not isinstance(value, (int, float)):
            continue
        label = record["label"]
        budget = budgets.get(label) or record.get("params", {}).get("budget")
        setting = BUDGET.sub("", label)
        data.setdefault(setting, {}).setdefault(budget, []).append(value)
        kinds[setting] = planners.get(label, record.get("planner"))
    return data, kinds


def studies(root):
    """env -> mode -> study directory."""
    found = {}
    candidates = [root] if (root / "config.json").exists() else sorted(p for p in root.iterdir() if (p / "config.json").exists())
    for directory in candidates:
        if not (directory / "trials.jsonl").exists():
            continue
        config = json.loads((directory / "config.json").read_text())
        found.setdefault(config["env"], {})[config.get("mode", "episodes")] = directory
    return found


def colour_of(settings, kinds):
    """UCT black, GBOP grey, each AAGS family its colour map, darker for larger alpha."""
    maps = ["Blues", "Reds", "Greens", "Purples", "Oranges", "PuRd", "YlOrBr", "BuGn", "Greys", "RdPu", "GnBu"]
    families = []
    for s in settings:
        if kinds.get(s) == "aags":
            family = ALPHA.sub("", s)
            if family not in families:
                families.append(family)
    colours = {}
    for s in settings:
        if kinds.get(s) == "uct":
            colours[s] = ("black", "-")
        elif kinds.get(s) == "gbop":
            colours[s] = ("0.55", "-")
        else:
            family = ALPHA.sub("", s)
            alpha = ALPHA.search(s)
            a = float(alpha.group(1)) if alpha else 0.5
            cmap = plt.get_cmap(maps[families.index(family) % len(maps)])
            colours[s] = (cmap(0.35 + 0.6 * a), "-" if families.index(family) < len(maps) else "--")
    return colours


def draw(ax, data, kinds, colours, rng, keep):
    for setting in data:  # the study's entry order (records are sorted by trial and entry)
        if not keep(setting):
            continue
        budgets = sorted(b for b in data[setting] if b is not None)
        if not budgets:
            continue
        stats = np.array([bootstrap(data[setting][b], rng) for b in budgets])
        colour, style = colours[setting]
        ax.plot(budgets, stats[:, 0], style, color=colour, marker="o", markersize=3, linewidth=1.2, label=setting)
        ax.fill_between(budgets, stats[:, 1], stats[:, 2], color=colour, alpha=0.15, linewidth=0)
    ax.set_xscale("log")
    ax.grid(True, which="both", alpha=0.3)


METRICS = {"score": ("episodes", "score (1 = optimal, 0 = random)"),
           "regret": ("decisions", "simple regret of the first decision"),
           "optimal": ("decisions", "share of optimal first decisions")}


def difference_interval(low, high, rng, resamples=2000):
    """Mean of high minus mean of low and its 95% bootstrap interval (independent samples)."""
    low, high = np.asarray(low, dtype=float), np.asarray(high, dtype=float)
    a = low[rng.integers(0, len(low), size=(resamples, len(low)))].mean(axis=1)
    b = high[rng.integers(0, len(high), size=(resamples, len(high)))].mean(axis=1)
    return high.mean() - low.mean(), np.quantile(b - a, 0.025), np.quantile(b - a, 0.975)


def trend_table(found, keep):
    """Does a setting get better with the budget? Per metric and setting, the change of the
    mean from the smallest to the largest budget in each environment, with its 95% bootstrap
    interval; "better" / "worse" count the environments whose interval excludes 0."""
    rng = np.random.default_rng(20260102)
    text = ""
    for metric, (preferred, _) in METRICS.items():
        rows = {}
        for env, modes in sorted(found.items()):
            mode = preferred if preferred in modes else next(iter(modes))
            data, _ = series_of(*read_study(modes[mode]), metric)
            for setting, by_budget in data.items():
                if not keep(setting):
                    continue
                budgets = sorted(b for b in by_budget if b is not None)
                if len(budgets) < 2:
                    continue
                change, lo, hi = difference_interval(by_budget[budgets[0]], by_budget[budgets[-1]], rng)
                up, down = (hi < 0, lo > 0) if metric == "regret" else (lo > 0, hi < 0)  # lower regret is better
                verdict = "better" if up else "worse" if down else "same"
                rows.setdefault(setting, []).append((env, change, verdict, budgets[0], budgets[-1]))
        if not rows:
            continue
        first = next(iter(rows.values()))[0]
        text += (f"Change of the mean {metric} from budget {first[3]} to {first[4]} (95% bootstrap interval excluding 0: "
                 "better / worse; else same), per environment:\n\n| setting | mean change | better | worse | envs |\n"
                 "|---|---:|---:|---:|---|\n")
        for setting, items in rows.items():
            better = [e for e, _, v, _, _ in items if v == "better"]
            worse = [e for e, _, v, _, _ in items if v == "worse"]
            mean_change = np.mean([c for _, c, _, _, _ in items])
            form = "{:+.2e}" if metric == "regret" else "{:+.3f}"
            detail = ", ".join(f"{e} {form.format(c)}{'↑' if v == 'better' else '↓' if v == 'worse' else ''}" for e, c, v, _, _ in items)
            text += f"| {setting} | {form.format(mean_change)} | {len(better)} | {len(worse)} | {detail} |\n"
        text += "\n"
    return text


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dir")
    parser.add_argument("--out")
    parser.add_argument("--labels", help="keep the settings whose label matches (re.search)")
    parser.add_argument("--split-alpha", action="store_true")
    parser.add_argument("--dpi", type=int, default=110)
    args = parser.parse_args()
    root = Path(args.dir)
    if not root.is_dir():
        fail(f"DIR = {root} is invalid: expected a directory written by scripts/run_suite.py or aags experiment")
    found = studies(root)
    if not found:
        fail(f"DIR = {root} is invalid: no study directory (config.json and trials.jsonl) in it")
    pattern = re.compile(args.labels) if args.labels else None
    keep = (lambda s: pattern.search(s) is not None) if pattern else (lambda s: True)
    out = Path(args.out) if args.out else root / "figures"
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for metric, (preferred, ylabel) in METRICS.items():
        per_env = {}
        for env, modes in sorted(found.items()):
            order = [preferred] + [m for m in modes if m != preferred]
            for mode in order:
                if mode not in modes:
                    continue
                data, kinds = series_of(*read_study(modes[mode]), metric)
                if data:
                    per_env[env] = (data, kinds, mode)
                    break
        if not per_env:
            continue
        if pattern and not any(keep(s) for data, _, _ in per_env.values() for s in data):
            fail(f"--labels = {args.labels} is invalid: matches no setting")
        # The settings kept, in the studies' entry order, so that the colours go to what is drawn.
        all_settings = [s for s in dict.fromkeys(s for data, _, _ in per_env.values() for s in data) if keep(s)]
        all_kinds = {s: k for _, kinds, _ in per_env.values() for s, k in kinds.items()}
        colours = colour_of(all_settings, all_kinds)
        envs = list(per_env)
        columns = min(3, len(envs))
        rows = (len(envs) + columns - 1) // columns
        figure, axes = plt.subplots(rows, columns, figsize=(5.2 * columns + 3.2, 3.6 * rows), squeeze=False)
        rng = np.random.default_rng(20260101)
        for k, env in enumerate(envs):
            ax = axes[k // columns][k % columns]
            data, kinds, mode = per_env[env]
            draw(ax, data, kinds, colours, rng, keep)
            ax.set_title(f"{env} ({mode})")
            ax.set_xlabel("budget (samples per decision)")
            ax.set_ylabel(ylabel)
        for k in range(len(envs), rows * columns):
            axes[k // columns][k % columns].axis("off")
        handles, labels = axes[0][0].get_legend_handles_labels()
        figure.legend(handles, labels, loc="center right", fontsize=7, frameon=False)
        figure.tight_layout(rect=(0, 0, 1 - 3.2 / (5.2 * columns + 3.2), 1))
        path = out / f"suite_{metric}.png"
        figure.savefig(path, dpi=args.dpi)
        plt.close(figure)
        written.append(path)

        if args.split_alpha:
            alphas = sorted({float(ALPHA.search(s).group(1)) for s in all_settings if ALPHA.search(s)})
            if alphas:
                figure, axes = plt.subplots(len(envs), len(alphas), figsize=(3.6 * len(alphas) + 3, 2.9 * len(envs)),
                                            squeeze=False, sharex=True)
                for i, env in enumerate(envs):
                    data, kinds, mode = per_env[env]
                    for j, a in enumerate(alphas):
                        def in_column(s, a=a):
                            match = ALPHA.search(s)
                            return keep(s) and (match is None or float(match.group(1)) == a)
                        draw(axes[i][j], data, kinds, colours, rng, in_column)
                        axes[i][j].set_title(f"{env}, AAGS alpha = {a:g}", fontsize=9)
                        if j == 0:
                            axes[i][j].set_ylabel(metric)
                handles, labels = [], []
                for ax in axes.flat:
                    for h, l in zip(*ax.get_legend_handles_labels()):
                        name = ALPHA.sub("", l)
                        if name not in labels:
                            handles.append(h)
                            labels.append(name)
                figure.legend(handles, labels, loc="center right", fontsize=7, frameon=False)
                figure.tight_layout(rect=(0, 0, 1 - 3 / (3.6 * len(alphas) + 3), 1))
                path = out / f"suite_{metric}_by_alpha.png"
                figure.savefig(path, dpi=args.dpi)
                plt.close(figure)
                written.append(path)
    summary_rows = []
    for metric, (preferred, _) in METRICS.items():
        per_env = {}
        for env, modes in sorted(found.items()):
            for mode in [preferred] + [m for m in modes if m != preferred]:
                if mode in modes:
                    data, kinds = series_of(*read_study(modes[mode]), metric)
                    if data:
                        per_env[env] = (data, kinds, mode)
                        break
        settings = list(dict.fromkeys(s for data, _, _ in per_env.values() for s in data if keep(s)))
        for setting in settings:
            budgets = sorted({b for data, _, _ in per_env.values() for b in data.get(setting, {}) if b is not None})
            for budget in budgets:
                means = {env: float(np.mean(data[setting][budget])) for env, (data, _, _) in per_env.items()
                         if budget in data.get(setting, {})}
                overall = float(np.mean(list(means.values()))) if len(means) == len(per_env) else None
                summary_rows.append((metric, per_env[next(iter(means))][2], setting, budget, means, overall))
    if summary_rows:
        envs = sorted(found)
        with open(out / "suite_summary.csv", "w") as f:
            f.write("metric,mode,setting,budget," + ",".join(envs) + ",mean\n")
            for metric, mode, setting, budget, means, overall in summary_rows:
                cells = ["" if env not in means else f"{means[env]:.6g}" for env in envs]
                f.write(f"{metric},{mode},\"{setting}\",{budget}," + ",".join(cells) +
                        f",{'' if overall is None else f'{overall:.6g}'}\n")
        with open(out / "suite_summary.md", "w") as f:
            for metric in METRICS:
                rows = [r for r in summary_rows if r[0] == metric]
                if not rows:
                    continue
                budgets = sorted({r[3] for r in rows})
                f.write(f"Mean {metric} over the environments ({', '.join(envs)}), per budget:\n\n")
                f.write("| setting | " + " | ".join(f"{b:,}".replace(",", " ") for b in budgets) + " |\n")
                f.write("|---|" + "---:|" * len(budgets) + "\n")
                for setting in dict.fromkeys(r[2] for r in rows):
                    cells = {r[3]: r[5] for r in rows if r[2] == setting}
                    form = "{:.2e}" if metric == "regret" else "{:.3f}"
                    f.write(f"| {setting} | " + " | ".join("" if cells.get(b) is None else form.format(cells[b])
                                                           for b in budgets) + " |\n")
                f.write("\n")
        with open(out / "suite_summary.md", "a") as f:
            f.write(trend_table(found, keep))
        written += [out / "suite_summary.csv", out / "suite_summary.md"]
    if not written:
        fail(f"DIR = {root} is invalid: no record has a score or a regret (a study on an environment with exact "
             "transitions writes them)")
    for path in written:
        print(path)


if __name__ == "__main__":
    main()
