#!/usr/bin/python3
"""Verdicts on the paper's four sailing claims for every family of an ablation study.

    /usr/bin/python3 scripts/ablation_verdicts.py runs/ablation [--decisions runs/ablation-decisions]

A *family* is the AAGS entries of configs/sailing-ablation.json that differ only in α:
labels "AAGS <rules> <confidence model> alpha=<α>". For each family, over the trials that
every entry of the study finished (paired: the same problems), with 95% percentile-bootstrap
CIs of paired differences (2 000 resamples of the trials, seed 2023):

  1. GBOP spends more reef steps than UCT and than robust AAGS:  GBOP − AAGS α=0 (reef) > 0
  2. reef steps rise with α:        reef(α=1) − reef(α=0) > 0 and no step between neighbouring
                                    α's falls significantly
  3. moderate α beats UCT in reward: reward(α=0.5) − reward(UCT) > 0
  4. α=0 and α=1 do worse than moderate α: the best of α ∈ {0.25, 0.5, 0.75} beats both
                                    α = 0 and α = 1 in reward

"holds" when the deciding CI lies above 0, "does not" when it lies below or contains 0 (the
CI is printed). With --decisions, the agreement of each entry's first decision with the
reference "UCT 50000" of a decisions study (aags report --reference) is added per α.
"""

import argparse
import collections
import json
import os
import re
import subprocess
import sys

import numpy as np

LABEL = re.compile(r"^AAGS (?P<rules>.+) (?P<model>logistic|calibrated) alpha=(?P<alpha>[0-9.]+)$")


def load(directory):
    by_label = collections.defaultdict(dict)
    with open(os.path.join(directory, "trials.jsonl")) as f:
        for line in f:
            try:
                r = json.loads(line)
            except json.JSONDecodeError:
                continue  # a line cut by an interrupted run
            by_label[r["label"]][r["trial"]] = r
    return by_label


def paired_ci(a, b, rng, resamples=2000):
    """Mean of a − b and its 95% percentile-bootstrap CI (a, b paired arrays)."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    idx = rng.integers(0, len(d), size=(resamples, len(d)))
    means = d[idx].mean(axis=1)
    return d.mean(), np.percentile(means, 2.5), np.percentile(means, 97.5)


def fmt(m, lo, hi, digits=0):
    return f"{m:+.{digits}f} [{lo:+.{digits}f}, {hi:+.{digits}f}]"


def agreement(decisions_dir, reference):
    out = subprocess.run([os.path.join(os.path.dirname(__file__), "..", "build", "aags"), "report", decisions_dir,
                          "--reference", reference, "--json"], capture_output=True, text=True, check=True).stdout
    return {e["label"]: e for e in json.loads(out)["entries"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dir")
    parser.add_argument("--decisions", help="a decisions study of the same entries (sailing-ablation-decisions.json)")
    parser.add_argument("--reference", default="UCT 50000")
    args = parser.parse_args()

    by_label = load(args.dir)
    trials = set.intersection(*(set(v) for v in by_label.values()))
    trials = sorted(trials)
    if not trials:
        sys.exit("ablation_verdicts.py: no trial is finished by every entry")
    rng = np.random.default_rng(2023)

    def series(label, field):
        return np.array([by_label[label][t][field] for t in trials], dtype=float)

    families = collections.OrderedDict()
    for label in by_label:
        m = LABEL.match(label)
        if m:
            families.setdefault((m["rules"], m["model"]), {})[float(m["alpha"])] = label
    agree = agreement(args.decisions, args.reference) if args.decisions else {}

    print(f"{len(trials)} paired trials (of {max(len(v) for v in by_label.values())} run by some entry)\n")
    uct_r, gbop_reef = series("UCT", "total_reward"), series("GBOP", "reef_steps")
    print(f"UCT reward {series('UCT', 'total_reward').mean():.0f}, reef {series('UCT', 'reef_steps').mean():.2f}; "
          f"GBOP reward {series('GBOP', 'total_reward').mean():.0f}, reef {gbop_reef.mean():.2f}\n")

    print("## Per entry: reward, reef steps, diagnostics" + (", agreement with " + args.reference if agree else ""))
    print("| rules | model | α | reward | reward − UCT [95% CI] | reef steps | h_margin | vacuous |"
          + (" agreement [95% CI] / chance |" if agree else ""))
    print("|---|---|---|---|---|---|---|---|" + ("---|" if agree else ""))
    for (rules, model), alphas in families.items():
        for alpha in sorted(alphas):
            label = alphas[alpha]
            r = series(label, "total_reward")
            reef = series(label, "reef_steps")
            diag = [by_label[label][t].get("diagnostics") or {} for t in trials]
            hm = np.nanmean([d.get("h_margin") if d.get("h_margin") is not None else np.nan for d in diag])
            vac = np.nanmean([d.get("vacuous_fraction") if d.get("vacuous_fraction") is not None else np.nan
                              for d in diag])
            row = (f"| {rules} | {model} | {alpha:g} | {r.mean():.0f} | {fmt(*paired_ci(r, uct_r, rng))} | "
                   f"{reef.mean():.2f} | {hm:.2g} | {vac:.2f} |")
            if agree:
                e = agree.get(label)
                a = e.get("agreement") if e else None
                row += (f" {a['rate']['mean']:.2f} [{a['rate']['low']:.2f}, {a['rate']['high']:.2f}] / {a['chance']:.2f} |"
                        if a else " — |")
            print(row)

    print("\n## Verdicts on the four sailing claims (holds / does not, with the deciding 95% CI)")
    print("| rules | model | 1. GBOP − AAGS α=0, reef | 2. reef(1) − reef(0); falls between neighbours | "
          "3. reward(0.5) − UCT | 4. best moderate − α=0 / − α=1, reward |")
    print("|---|---|---|---|---|---|")
    for (rules, model), alphas in families.items():
        a = sorted(alphas)
        reef = {x: series(alphas[x], "reef_steps") for x in a}
        rew = {x: series(alphas[x], "total_reward") for x in a}
        cells = []
        if 0 in alphas:
            m, lo, hi = paired_ci(gbop_reef, reef[0], rng)
            cells.append(f"{'holds' if lo > 0 else 'does not'}: {fmt(m, lo, hi, 2)}")
        else:
            cells.append("—")
        if 0 in alphas and 1 in alphas:
            m, lo, hi = paired_ci(reef[1], reef[0], rng)
            falls = [f"{x}→{y}" for x, y in zip(a, a[1:]) if paired_ci(reef[y], reef[x], rng)[2] < 0]
            ok = lo > 0 and not falls
            cells.append(f"{'holds' if ok else 'does not'}: {fmt(m, lo, hi, 2)}" + (f"; falls {', '.join(falls)}" if falls else ""))
        else:
            cells.append("—")
        if 0.5 in alphas:
            m, lo, hi = paired_ci(rew[0.5], uct_r, rng)
            cells.append(f"{'holds' if lo > 0 else 'does not'}: {fmt(m, lo, hi)} ({m / uct_r.mean():+.0%})")
        else:
            cells.append("—")
        moderate = [x for x in (0.25, 0.5, 0.75) if x in alphas]
        if moderate and 0 in alphas and 1 in alphas:
            best = max(moderate, key=lambda x: rew[x].mean())
            m0 = paired_ci(rew[best], rew[0], rng)
            m1 = paired_ci(rew[best], rew[1], rng)
            ok = m0[1] > 0 and m1[1] > 0
            cells.append(f"{'holds' if ok else 'does not'} (α={best:g}): {fmt(*m0)} / {fmt(*m1)}")
        else:
            cells.append("—")
        print(f"| {rules} | {model} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
