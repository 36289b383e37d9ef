#!/usr/bin/env python3
"""Runs the truth suite (docs/EXPERIMENTS.md "Planning quality: the truth suite").

    /usr/bin/python3 scripts/run_suite.py configs/suite.json --out runs/suite [--threads 2]
        [--aags build/aags] [--envs frozenlake,gambler] [--modes decisions] [--plot]

A suite spec (configs/suite.json, configs/suite-quick.json) lists the textbook environments,
the planner *families* (one line each: a label, a planner, its params; AAGS families are
swept over the spec's alphas) and, per mode ("decisions": the first decision's regret;
"episodes": the episode's score), the trials, the budgets and optionally the families
("families": labels) that mode runs. Every family is swept over the mode's budgets.

Each (environment, mode, family) is its own study, OUT/studies/<env>/<mode>/<family>/,
run by `aags experiment --resume`: a re-run does only what is missing, and a family added
to the spec (one line) runs alone, leaving the others' records as they are. Since a record
depends only on the master seed, the trial and its label (the seeding contract,
docs/EXPERIMENTS.md "Seeds"), the records of all families of one (environment, mode) are
exactly those one study of all their entries would write; they are gathered into
OUT/<env>-<mode>/ (config.json with every entry, trials.jsonl sorted by trial and entry),
a study directory `aags report` and scripts/plot_suite.py read like any other. The report
(`--baseline UCT --pair-by budget`) goes to OUT/<env>-<mode>/report.txt and summary.csv.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SPEC_KEYS = {"description", "master_seed", "gamma", "alphas", "environments", "modes", "planners"}
MODE_KEYS = {"trials", "budgets", "steps", "families"}
FAMILY_KEYS = {"label", "planner", "params"}


def fail(message):
    print(f"run_suite.py: {message}", file=sys.stderr)
    sys.exit(2)


def slug(label):
    """The file-name form of a label (as label_slug in src/experiment/records.cpp)."""
    text = re.sub(r"[^A-Za-z0-9.\-]+", "_", label).strip("_")
    return text or "entry"


def load_spec(path):
    try:
        spec = json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError) as error:
        fail(f"SPEC = {path} is invalid: {error}")
    if not isinstance(spec, dict):
        fail(f"SPEC = {path} is invalid: expected a JSON object")
    unknown = set(spec) - SPEC_KEYS
    if unknown:
        fail(f"SPEC key {sorted(unknown)[0]} is invalid: unknown key; allowed keys: {', '.join(sorted(SPEC_KEYS))}")
    for key in ("master_seed", "environments", "modes", "planners"):
        if key not in spec:
            fail(f"SPEC key {key} is invalid: (missing) this key is required")
    for name, mode in spec["modes"].items():
        if name not in ("decisions", "episodes"):
            fail(f"modes.{name} is invalid: expected \"decisions\" or \"episodes\"")
        extra = set(mode) - MODE_KEYS
        if extra:
            fail(f"modes.{name}.{sorted(extra)[0]} is invalid: unknown key; allowed keys: {', '.join(sorted(MODE_KEYS))}")
        for key in ("trials", "budgets"):
            if key not in mode:
                fail(f"modes.{name}.{key} is invalid: (missing) this key is required")
    labels = set()
    for i, family in enumerate(spec["planners"]):
        extra = set(family) - FAMILY_KEYS
        if extra:
            fail(f"planners[{i}].{sorted(extra)[0]} is invalid: unknown key; allowed keys: {', '.join(sorted(FAMILY_KEYS))}")
        if family.get("label") in labels:
            fail(f"planners[{i}].label = {family.get('label')!r} is invalid: labels must be distinct")
        labels.add(family.get("label"))
    for name, mode in spec["modes"].items():
        for label in mode.get("families", []):
            if label not in labels:
                fail(f"modes.{name}.families: {label!r} is invalid: expected a label of planners: {sorted(labels)}")
    return spec


def family_entry(spec, family, budgets):
    """The study entry of one family: swept over the budgets (and AAGS over the alphas)."""
    sweep = {"budget": budgets}
    label = family["label"]
    if family["planner"] == "aags" and "alpha" not in family.get("params", {}):
        sweep = {"alpha": spec.get("alphas", [0, 0.25, 0.5, 0.75, 1]), "budget": budgets}
        label += " alpha={alpha}"
    return {"label": label + " budget={budget}", "planner": family["planner"],
            "params": family.get("params", {}), "sweep": sweep}


def study_config(spec, env, env_config, mode_name, mode, family):
    config = {
        "description": f"truth suite: {family['label']} on {env}, mode {mode_name} (scripts/run_suite.py)",
        "env": env,
        "env_config": env_config,
        "trials": mode["trials"],
        "mode": mode_name,
        "master_seed": spec["master_seed"],
        "planners": [family_entry(spec, family, mode["budgets"])],
    }
    if "gamma" in spec:
        config["gamma"] = spec["gamma"]
    if mode_name == "episodes" and "steps" in mode:
        config["steps"] = mode["steps"]
    return config


def gather(out_dir, study_dirs):
    """OUT/<env>-<mode>/: every family's resolved entries and records as one study."""
    configs = [json.loads((d / "config.json").read_text()) for d in study_dirs]
    combined = dict(configs[0])
    combined["planners"] = [entry for c in configs for entry in c["planners"]]
    order = {entry["label"]: i for i, entry in enumerate(combined["planners"])}
    records = []
    for d in study_dirs:
        path = d / "trials.jsonl"
        if path.exists():
            records += [line for line in path.read_text().splitlines() if line.strip()]
    keyed = sorted(records, key=lambda line: (json.loads(line)["trial"], order[json.loads(line)["label"]]))
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "config.json").write_text(json.dumps(combined, indent=2) + "\n")
    (out_dir / "trials.jsonl").write_text("".join(line + "\n" for line in keyed))
    return len(keyed)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("spec")
    parser.add_argument("--out", required=True)
    parser.add_argument("--aags", default=str(ROOT / "build" / "aags"), help="the aags binary (default build/aags)")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--envs", help="comma-separated subset of the spec's environments")
    parser.add_argument("--modes", help="comma-separated subset of the spec's modes")
    parser.add_argument("--plot", action="store_true", help="then run scripts/plot_suite.py on OUT")
    args = parser.parse_args()
    spec = load_spec(args.spec)
    out = Path(args.out)
    envs = list(spec["environments"])
    if args.envs:
        envs = args.envs.split(",")
        for env in envs:
            if env not in spec["environments"]:
                fail(f"--envs = {env} is invalid: expected one of {', '.join(spec['environments'])}")
    modes = list(spec["modes"])
    if args.modes:
        modes = args.modes.split(",")
        for mode in modes:
            if mode not in spec["modes"]:
                fail(f"--modes = {mode} is invalid: expected one of {', '.join(spec['modes'])}")

    timings = {}
    for env in envs:
        for mode_name in modes:
            mode = spec["modes"][mode_name]
            chosen = mode.get("families")
            families = [f for f in spec["planners"] if chosen is None or f["label"] in chosen]
            study_dirs = []
            for family in families:
                config = study_config(spec, env, spec["environments"][env], mode_name, mode, family)
                study_dir = out / "studies" / env / mode_name / slug(family["label"])
                study_dir.mkdir(parents=True, exist_ok=True)
                config_path = study_dir.parent / (slug(family["label"]) + ".config.json")
                config_path.write_text(json.dumps(config, indent=2) + "\n")
                command = [args.aags, "experiment", str(config_path), "--out", str(study_dir), "--resume",
                           "--threads", str(args.threads), "--quiet"]
                start = time.time()
                cpu_start = os.times()
                run = subprocess.run(command, capture_output=True, text=True)
                if run.returncode != 0:
                    fail(f"{' '.join(command)} failed ({run.returncode}): {run.stderr.strip()}")
                cpu_end = os.times()
                cpu = (cpu_end.children_user - cpu_start.children_user) + (cpu_end.children_system - cpu_start.children_system)
                timings[f"{env} {mode_name} {family['label']}"] = {"seconds": time.time() - start, "cpu_seconds": cpu,
                                                                   "run": json.loads(run.stdout)}
                print(f"{env} {mode_name} {family['label']}: {json.loads(run.stdout)['run']} jobs run, "
                      f"{time.time() - start:.1f} s, {cpu:.1f} s CPU", file=sys.stderr)
                study_dirs.append(study_dir)
            combined = out / f"{env}-{mode_name}"
            count = gather(combined, study_dirs)
            # Paired by budget against the first UCT family (none: no differences).
            baseline = next((f["label"] for f in families if f["planner"] == "uct"), None)
            pairing = ["--baseline", baseline, "--pair-by", "budget"] if baseline else []
            report = subprocess.run([args.aags, "report", str(combined), *pairing, "--csv"], capture_output=True,
                                    text=True)
            if report.returncode != 0:
                fail(f"aags report {combined} failed: {report.stderr.strip()}")
            (combined / "report.txt").write_text(report.stdout)
            print(f"{combined}: {count} records", file=sys.stderr)
    timing_path = out / "timings.json"
    previous = json.loads(timing_path.read_text()) if timing_path.exists() else {}
    previous.update(timings)
    timing_path.write_text(json.dumps(previous, indent=2) + "\n")
    if args.plot:
        plot = subprocess.run([sys.executable, str(ROOT / "scripts" / "plot_suite.py"), str(out)])
        if plot.returncode != 0:
            sys.exit(plot.returncode)


if __name__ == "__main__":
    main()
