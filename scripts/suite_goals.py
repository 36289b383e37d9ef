#!/usr/bin/python3
"""The consistency goals, checked on a truth-suite run (docs/EXPERIMENTS.md, "Planning quality:
the truth suite"; docs/ALGORITHMS.md §10).

    /usr/bin/python3 scripts/suite_goals.py runs/suite [--family "AAGS consistent"] [--md OUT.md]

Reads OUT/<env>-decisions/trials.jsonl and OUT/<env>-episodes/trials.jsonl as
scripts/run_suite.py gathers them and prints, for one AAGS family (every α of the suite) against
UCT and GBOP, with paired 95% percentile-bootstrap intervals (trials resampled within each
environment, the same indices for both sides: a trial is the same start and model seeds for
every planner; 4 000 resamples, seed 2023):

* mean score over the environments minus UCT's, at every episode budget >= 1 000 (--min-budget), and α = 0's
  minus GBOP's ("at least": the interval's upper end is >= 0; "above": its lower end is > 0);
* the share of optimal first decisions at the largest decision budget, per environment where
  UCT or GBOP reaches 0.9;
* regret against the budget: every environment and α where the mean regret at a budget exceeds
  the previous budget's by the interval (a decision less informed with more samples);
* the attitude where the truth is known: cliff falls per episode (each fall costs -100 and a
  step elsewhere -1, so falls = (-total_reward - steps) / 99) and the share of RiverSwim episodes
  that reach the last state (min_distance 0), α against α = 0, paired.
"""

import argparse
import collections
import json
import re
import sys
from pathlib import Path

import numpy as np

LABEL = re.compile(r"^(?P<family>.*?)(?: alpha=(?P<alpha>[\d.]+))? budget=(?P<budget>\d+)$")
RESAMPLES = 4000


def load(root, env, mode):
    """{(family, alpha, budget): {trial: record}} of one environment and mode."""
    path = Path(root) / f"{env}-{mode}" / "trials.jsonl"
    out = collections.defaultdict(dict)
    if not path.exists():
        return out
    for line in path.read_text().splitlines():
        r = json.loads(line)
        m = LABEL.match(r["label"])
        if not m:
            continue
        alpha = float(m["alpha"]) if m["alpha"] is not None else None
        out[(m["family"], alpha, int(m["budget"]))][r["trial"]] = r
    return out


def paired_mean_difference(per_env, rng):
    """per_env: list of (a, b) paired arrays, one per environment. The mean over environments of
    mean(a - b), and its bootstrap interval (trials resampled within each environment)."""
    diffs = [np.asarray(a, float) - np.asarray(b, float) for a, b in per_env]
    point = float(np.mean([d.mean() for d in diffs]))
    boots = np.zeros(RESAMPLES)
    for d in diffs:
        idx = rng.integers(0, len(d), size=(RESAMPLES, len(d)))
        boots += d[idx].mean(axis=1)
    boots /= len(diffs)
    lo, hi = np.percentile(boots, [2.5, 97.5])
    return point, float(lo), float(hi)


def fmt(point, lo, hi, digits=2):
    return f"{point:+.{digits}f} [{lo:+.{digits}f}, {hi:+.{digits}f}]"


def verdict(lo, hi):
    return "above" if lo > 0 else "at least (not below)" if hi >= 0 else "**below**"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("suite", help="a run_suite.py output directory")
    parser.add_argument("--family", default="AAGS consistent", help="the AAGS family to check (its label)")
    parser.add_argument("--md", help="also write the tables to this Markdown file")
    parser.add_argument("--min-budget", type=int, default=1000,
                        help="the smallest episode budget of the score comparison (default 1000)")
    args = parser.parse_args()
    root = Path(args.suite)
    envs = sorted({p.name.rsplit("-", 1)[0] for p in root.glob("*-decisions")} |
                  {p.name.rsplit("-", 1)[0] for p in root.glob("*-episodes")})
    if not envs:
        sys.exit(f"suite_goals.py: {root} holds no <env>-decisions or <env>-episodes directory "
                 "(expected a scripts/run_suite.py output directory)")
    decisions = {e: load(root, e, "decisions") for e in envs}
    episodes = {e: load(root, e, "episodes") for e in envs}
    alphas = sorted({k[1] for e in envs for k in list(decisions[e]) + list(episodes[e])
                     if k[0] == args.family and k[1] is not None})
    if not alphas:
        sys.exit(f"suite_goals.py: no entries of the family {args.family!r} in {root} "
                 "(--family takes a label of the suite spec's planners)")
    rng = np.random.default_rng(2023)
    lines = []

    def say(text=""):
        lines.append(text)
        print(text)

    def paired(env, key_a, key_b, value):
        a, b = episodes[env].get(key_a, {}), episodes[env].get(key_b, {})
        trials = sorted(set(a) & set(b))
        trials = [t for t in trials if value(a[t]) is not None and value(b[t]) is not None]
        return [value(a[t]) for t in trials], [value(b[t]) for t in trials]

    score = lambda r: r.get("score")
    ep_budgets = sorted({k[2] for e in envs for k in episodes[e] if k[0] == args.family})
    envs_scored = [e for e in envs if any(k[0] == args.family for k in episodes[e])]

    say(f"## Mean score minus the baseline's, over {len(envs_scored)} environments "
        f"({args.family}; paired 95% bootstrap intervals)")
    say()
    compared = [b for b in ep_budgets if b >= args.min_budget]
    say("| α | baseline | " + " | ".join(f"budget {b}" for b in compared) + " |")
    say("|---|---|" + "---|" * len(compared))
    for alpha in alphas:
        for baseline in (["UCT", "GBOP"] if alpha == 0 else ["UCT"]):
            cells = []
            for b in compared:
                pairs = [paired(e, (args.family, alpha, b), (baseline, None, b), score) for e in envs_scored]
                pairs = [p for p in pairs if p[0]]
                if not pairs:
                    cells.append("–")
                    continue
                point, lo, hi = paired_mean_difference(pairs, rng)
                cells.append(f"{fmt(point, lo, hi)} {verdict(lo, hi)}")
            say(f"| {alpha:g} | {baseline} | " + " | ".join(cells) + " |")
    say()

    # Optimal first decisions at the largest budget, where a baseline reaches 0.9.
    dec_budgets = sorted({k[2] for e in envs for k in decisions[e] if k[0] == args.family})
    if dec_budgets:
        top = dec_budgets[-1]
        share = lambda e, key: (np.mean([r["regret"] <= 1e-12 for r in decisions[e][key].values()])
                                if decisions[e].get(key) else float("nan"))
        say(f"## Share of optimal first decisions at budget {top}, where UCT or GBOP reaches 0.9")
        say()
        say("| environment | UCT | GBOP | " + " | ".join(f"α = {a:g}" for a in alphas) + " |")
        say("|---|---|---|" + "---|" * len(alphas))
        for e in envs:
            uct, gbop = share(e, ("UCT", None, top)), share(e, ("GBOP", None, top))
            if not (uct >= 0.9 or gbop >= 0.9):
                continue
            cells = [share(e, (args.family, a, top)) for a in alphas]
            say(f"| {e} | {uct:.2f} | {gbop:.2f} | " +
                " | ".join(f"{c:.2f}" if c >= 0.9 else f"**{c:.2f}**" for c in cells) + " |")
        say()

        # Regret against the budget: increases that the interval shows.
        say("## Regret that rises with the budget (mean at a budget minus at the previous one, "
            "interval above 0)")
        say()
        rises = []
        for e in envs:
            for a in alphas:
                for b0, b1 in zip(dec_budgets, dec_budgets[1:]):
                    r0 = [r["regret"] for r in decisions[e].get((args.family, a, b0), {}).values()]
                    r1 = [r["regret"] for r in decisions[e].get((args.family, a, b1), {}).values()]
                    if not r0 or not r1:
                        continue
                    r0, r1 = np.asarray(r0), np.asarray(r1)
                    boots = (r1[rng.integers(0, len(r1), (RESAMPLES, len(r1)))].mean(1) -
                             r0[rng.integers(0, len(r0), (RESAMPLES, len(r0)))].mean(1))
                    lo, hi = np.percentile(boots, [2.5, 97.5])
                    if lo > 0:
                        rises.append(f"{e} α = {a:g}: {b0} → {b1}, {r1.mean() - r0.mean():+.2e} "
                                     f"[{lo:+.2e}, {hi:+.2e}]")
        say("none" if not rises else "\n".join(f"* {r}" for r in rises))
        say()

    # The attitude where the truth is known.
    def falls(r):
        return (-r["total_reward"] - r["steps"]) / 99.0

    def reached(r):
        return 1.0 if r.get("min_distance") == 0 else 0.0

    for env, metric, name in (("cliff", falls, "cliff falls per episode"),
                              ("riverswim", reached, "share of episodes reaching the last state")):
        if env not in episodes or not any(k[0] == args.family for k in episodes[env]):
            continue
        say(f"## {env}: {name}, and α minus α = 0 (paired)")
        say()
        say("| budget | " + " | ".join(f"α = {a:g}" for a in alphas) + " |")
        say("|---|" + "---|" * len(alphas))
        for b in ep_budgets:
            cells = []
            for a in alphas:
                records = episodes[env].get((args.family, a, b), {})
                if not records:
                    cells.append("–")
                    continue
                mean = np.mean([metric(r) for r in records.values()])
                if a == alphas[0]:
                    cells.append(f"{mean:.2f}")
                    continue
                x, y = paired(env, (args.family, a, b), (args.family, alphas[0], b), metric)
                point, lo, hi = paired_mean_difference([(x, y)], rng)
                cells.append(f"{mean:.2f} ({fmt(point, lo, hi, 1)})")
            say(f"| {b} | " + " | ".join(cells) + " |")
        say()

    if args.md:
        Path(args.md).write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
