#!/usr/bin/python3
"""Figures of a study directory written by `aags experiment` (paper Figs. 1, 3-5).

Usage: /usr/bin/python3 scripts/plot_results.py DIR [--out FIGDIR] [--window W] [--by KEY]
                                                [--episode-label LABEL] [--episode-trial I]

Writes PNGs into FIGDIR (default DIR/figures):
  reward_vs_distance.png  total reward against initial start-goal distance, two panels:
                          (a) UCT, GBOP and AAGS alpha=0, (b) AAGS per swept key, e.g. per
                          alpha (paper Fig. 5) or per budget;
  reef_vs_distance.png    reef steps against initial distance, same panels (paper Fig. 4);
  by_KEY.png              sailing studies that sweep KEY (a params key whose value differs
                          between entries of one planner, e.g. alpha or budget; or --by KEY):
                          (a) mean total reward and (b) mean reef steps against KEY with 95%
                          normal intervals (mean +- 1.96 SE over the trials), one line per
                          series (the entries that differ only in KEY, named by their label
                          without " KEY=value"), an entry without KEY a dashed level;
  tunnel_paths.png        grid studies with --record-episodes: the agent's path for each
                          alpha (columns) and horizon (rows) (paper Fig. 1);
  sailing_episode.png     sailing studies with --record-episodes: one episode drawn over
                          its initial wind field with start, goal, reefs and track (Fig. 3).

Curves are moving averages over the trials sorted by initial distance (window W trials,
default max(5, n/10)), as in the paper; the band is the moving mean +- 1.96 standard
errors of the window (a pointwise normal 95% interval).
"""
import argparse
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load_study(directory):
    with open(os.path.join(directory, "config.json")) as f:
        config = json.load(f)
    records = []
    with open(os.path.join(directory, "trials.jsonl")) as f:
        for line in f:
            if line.endswith("\n") and line.strip():
                records.append(json.loads(line))
    return config, records


def moving_average(x, y, window):
    """Moving mean and 1.96-standard-error band of y over x sorted, `window` points wide."""
    order = np.argsort(x, kind="stable")
    x, y = np.asarray(x, float)[order], np.asarray(y, float)[order]
    n = len(x)
    window = max(1, min(window, n))
    centres, means, halves = [], [], []
    for start in range(0, n - window + 1):
        xs, ys = x[start:start + window], y[start:start + window]
        centres.append(xs.mean())
        means.append(ys.mean())
        sd = ys.std(ddof=1) if window > 1 else 0.0
        halves.append(1.96 * sd / math.sqrt(window))
    return np.array(centres), np.array(means), np.array(halves)


def entry_groups(config, records):
    """(baselines, per_alpha): lists of (label, records) in config order."""
    by_label = {}
    for r in records:
        by_label.setdefault(r["label"], []).append(r)
    baselines, per_alpha = [], []
    for entry in config["planners"]:
        label, planner = entry["label"], entry["planner"]
        rs = by_label.get(label, [])
        if not rs:
            continue
        alpha = rs[0]["params"].get("alpha")
        if planner in ("uct", "gbop"):
            baselines.append((label, rs))
        elif planner == "aags":
            per_alpha.append((label, rs))
            if alpha == 0:
                baselines.append((label, rs))
    return baselines, per_alpha


def value_text(value):
    """A sweep value as a label shows it (study.hpp): a string as is, anything else as JSON."""
    return value if isinstance(value, str) else json.dumps(value)


def entry_value(entry, records, key):
    """The entry's value of `key`: its config params' (as written), else its records' resolved params'."""
    if key in entry.get("params", {}):
        return entry["params"][key]
    for r in records:
        if r["label"] == entry["label"] and key in r.get("params", {}):
            return r["params"][key]
    return None


def swept_keys(config, planners=None):
    """The params keys whose value differs between two config entries of one planner, in
    the order of their first appearance (only the entries of `planners` when given)."""
    keys, values = [], {}
    for entry in config["planners"]:
        if planners is not None and entry["planner"] not in planners:
            continue
        for key, value in entry.get("params", {}).items():
            if key == "seed":
                continue
            seen = values.setdefault((entry["planner"], key), [])
            if value not in seen:
                seen.append(value)
            if len(seen) > 1 and key not in keys:
                keys.append(key)
    return keys


def series_by_key(config, records, key):
    """[(name, [(value, records), ...]), ...] in config order: entries that differ only in
    `key` form one series, named by the label without " key=value"; an entry without the
    key is a series with the value None."""
    by_label = {}
    for r in records:
        by_label.setdefault(r["label"], []).append(r)
    series = {}
    for entry in config["planners"]:
        rs = by_label.get(entry["label"], [])
        if not rs:
            continue
        value = entry_value(entry, records, key)
        others = {k: v for k, v in entry.get("params", {}).items() if k != key}
        group = (entry["planner"], json.dumps(others, sort_keys=True))
        name = entry["label"]
        if value is not None:
            token = f" {key}={value_text(value)}"
            name = name.replace(token, "", 1) if token in name else name.replace(value_text(value), key)
        series.setdefault(group, [name, []])[1].append((value, rs))
    return [(name, points) for name, points in series.values()]


def plot_by_key(config, records, key, path):
    """Mean total reward (a) and reef steps (b) against `key`, one line per series."""
    groups = series_by_key(config, records, key)
    xs = [v for _, points in groups for v, _ in points if isinstance(v, (int, float)) and not isinstance(v, bool)]
    numeric = len(xs) > 0 and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                  for _, points in groups for v, _ in points if v is not None)
    categories = [] if numeric else sorted({value_text(v) for _, points in groups for v, _ in points if v is not None})
    log_x = numeric and min(xs) > 0 and max(xs) / min(xs) >= 20
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.8))
    for ax, metric, ylabel, title in [(axes[0], "total_reward", "total reward", f"(a) total reward per {key}"),
                                      (axes[1], "reef_steps", "reef steps", f"(b) reef steps per {key}")]:
        for index, (name, points) in enumerate(groups):
            colour = f"C{index % 10}"
            rows = []
            for value, rs in points:
                ys = np.array([r[metric] for r in rs], float)
                half = 1.96 * ys.std(ddof=1) / math.sqrt(len(ys)) if len(ys) > 1 else 0.0
                rows.append((value, ys.mean(), half, len(ys)))
            n = max(row[3] for row in rows)
            if len(rows) == 1 and rows[0][0] is None:
                _, mean, half, _ = rows[0]
                ax.axhline(mean, ls="--", lw=1.2, color=colour, label=f"{name} (no {key}; n={n})")
                ax.axhspan(mean - half, mean + half, color=colour, alpha=0.08, linewidth=0)
                continue
            rows = [row for row in rows if row[0] is not None]
            if numeric:
                rows.sort(key=lambda row: row[0])
                x = [row[0] for row in rows]
            else:
                x = [categories.index(value_text(row[0])) for row in rows]
            ax.errorbar(x, [row[1] for row in rows], yerr=[row[2] for row in rows], marker="o", capsize=3,
                        color=colour, label=f"{name} (n={n})")
        if log_x:
            ax.set_xscale("log")
        if not numeric:
            ax.set_xticks(range(len(categories)), categories)
        ax.set_title(title)
        ax.set_xlabel(key)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"mean over trials per {key}; bars = 95% normal interval (mean ± 1.96 SE)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def aags_panel_title(config):
    """Panel (b) of the distance figures: the AAGS entries per the keys they sweep."""
    keys = swept_keys(config, planners=("aags",))
    return f"(b) AAGS per {', '.join(keys) if keys else 'entry'}"


def plot_metric(config, records, metric, ylabel, path, window):
    baselines, per_alpha = entry_groups(config, records)
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.8), sharey=True)
    panels = [(axes[0], baselines, "(a) baselines and robust AAGS"), (axes[1], per_alpha, aags_panel_title(config))]
    for ax, group, title in panels:
        colours = plt.cm.viridis(np.linspace(0, 0.9, max(1, len(group)))) if group is per_alpha else [None] * len(group)
        for (label, rs), colour in zip(group, colours):
            x = [r["initial_distance"] for r in rs]
            y = [r[metric] for r in rs]
            w = window or max(5, len(rs) // 10)
            cx, m, h = moving_average(x, y, w)
            line, = ax.plot(cx, m, label=f"{label} (n={len(rs)})", color=colour)
            ax.fill_between(cx, m - h, m + h, color=line.get_color(), alpha=0.15, linewidth=0)
        ax.set_title(title)
        ax.set_xlabel("initial distance start-goal (cells)")
        ax.grid(alpha=0.3)
        if group:
            ax.legend(fontsize=8)
    axes[0].set_ylabel(ylabel)
    fig.suptitle(f"{ylabel} vs initial distance: moving average over trials sorted by distance, band = ±1.96 SE")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def episode_files(directory):
    folder = os.path.join(directory, "episodes")
    if not os.path.isdir(folder):
        return []
    return sorted(os.path.join(folder, name) for name in os.listdir(folder) if name.endswith(".json"))


def load_trace(path):
    with open(path) as f:
        return json.load(f)


def path_families(params):
    """Groups entries into families, the entries that differ only in alpha and horizon (e.g.
    the paper's rules and a variant in one study): (family index per label, family names).
    A family is named by its first label up to " alpha="; a study of one family has the
    name "" (the panel titles then need none)."""
    index, family_of, names = {}, {}, []
    for label, p in params.items():
        key = json.dumps({k: v for k, v in p.items() if k not in ("alpha", "horizon", "seed")}, sort_keys=True)
        if key not in index:
            index[key] = len(names)
            names.append(label.split(" alpha=")[0])
        family_of[label] = index[key]
    if len(names) == 1:
        names = [""]
    return family_of, names


def plot_tunnel_paths(directory, records, path):
    files = episode_files(directory)
    if not files:
        return False
    traces = {}
    for file in files:
        t = load_trace(file)
        traces.setdefault(t["label"], []).append(t)
    params = {r["label"]: r["params"] for r in records}
    alphas = sorted({p.get("alpha") for p in params.values() if "alpha" in p}, reverse=True)
    horizons = sorted({p.get("horizon") for p in params.values() if "horizon" in p})
    if not alphas or not horizons:
        return False
    family_of, family_names = path_families(params)
    rows = [(f, h) for f in range(len(family_names)) for h in horizons]
    fig, axes = plt.subplots(len(rows), len(alphas), figsize=(3.2 * len(alphas), 1.6 * len(rows) + 0.8),
                             squeeze=False)
    for row, (family, horizon) in enumerate(rows):
        for col, alpha in enumerate(alphas):
            ax = axes[row][col]
            labels = [l for l, p in params.items()
                      if p.get("alpha") == alpha and p.get("horizon") == horizon and family_of[l] == family]
            for label in labels:
                for t in traces.get(label, []):
                    xs = [s["x"] for s in t["states"]]
                    ys = [s["y"] for s in t["states"]]
                    jitter = 0.08 * (t["trial"] % 5 - 2)
                    ax.plot(np.array(xs) + jitter, np.array(ys) + jitter, "-", lw=1.2, alpha=0.7)
                    w, h = t["width"], t["height"]
                    ax.set_xlim(-0.5, w - 0.5)
                    ax.set_ylim(-0.5, h - 0.5)
                    ax.plot(*t["goal"], "g*", ms=12)
                    if "trap" in t:
                        ax.plot(*t["trap"], "rx", ms=10, mew=2)
                    ax.plot(xs[0], ys[0], "ko", ms=5)
            name = family_names[family]
            ax.set_title((name + ": " if name else "") + f"alpha={alpha}, horizon={horizon}", fontsize=8 if name else 9)
            ax.set_aspect("equal")
            ax.tick_params(labelsize=6)
    fig.suptitle("Tunnel paths (black dot start, green star goal, red x trap); one line per trial")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return True


DX = [0, -1, -1, -1, 0, 1, 1, 1]
DY = [-1, -1, 0, 1, 1, 1, 0, -1]


def plot_sailing_episode(directory, path, label=None, trial=None):
    files = episode_files(directory)
    chosen = None
    for file in files:
        t = load_trace(file)
        if "wind" not in t["states"][0]:
            return False
        if (label is None or t["label"] == label) and (trial is None or t["trial"] == trial):
            chosen = t
            break
    if chosen is None:
        return False
    t = chosen
    w, h = t["width"], t["height"]
    wind = np.array([int(c) for c in t["states"][0]["wind"]]).reshape(h, w)  # row y, column x
    gx, gy = np.meshgrid(np.arange(w), np.arange(h))
    u = np.array(DX)[wind] / np.hypot(np.array(DX)[wind], np.array(DY)[wind])
    v = np.array(DY)[wind] / np.hypot(np.array(DX)[wind], np.array(DY)[wind])
    fig, ax = plt.subplots(figsize=(7.5, 7.5))
    reef = np.zeros((h, w))
    reef[0, :] = reef[-1, :] = reef[:, 0] = reef[:, -1] = 1
    ax.imshow(reef, origin="lower", cmap="Reds", alpha=0.35, extent=(-0.5, w - 0.5, -0.5, h - 0.5))
    ax.quiver(gx, gy, u, v, color="0.55", scale=1.2 * max(w, h), width=0.002, headwidth=4)
    xs = [s["x"] for s in t["states"]]
    ys = [s["y"] for s in t["states"]]
    ax.plot(xs, ys, "-o", color="tab:blue", ms=3, lw=1.5, label="boat track")
    ax.plot(xs[0], ys[0], "ks", ms=9, label="start")
    ax.plot(*t["goal"], "g*", ms=16, label="goal")
    ax.set_xlim(-0.5, w - 0.5)
    ax.set_ylim(-0.5, h - 0.5)
    ax.set_aspect("equal")
    total = sum(t["rewards"])
    reefs = sum(1 for s in t["states"][1:] if s["x"] in (0, w - 1) or s["y"] in (0, h - 1))
    ax.set_title(f"{t['label']}, trial {t['trial']}: total reward {total:.1f}, reef steps {reefs}\n"
                 "arrows: initial wind field; red border: reefs")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return True


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("dir")
    parser.add_argument("--out", help="figure directory (default DIR/figures)")
    parser.add_argument("--window", type=int, default=0, help="moving-average window in trials")
    parser.add_argument("--by", action="append", metavar="KEY",
                        help="draw by_KEY.png for this params key (repeatable; default: every swept key)")
    parser.add_argument("--labels", metavar="REGEX",
                        help="draw only the entries whose label matches this regular expression (re.search)")
    parser.add_argument("--episode-label", help="label of the sailing episode to draw")
    parser.add_argument("--episode-trial", type=int, help="trial of the sailing episode to draw")
    args = parser.parse_args(argv)
    try:
        config, records = load_study(args.dir)
    except (OSError, json.JSONDecodeError) as error:
        print(f"plot_results.py: error: {error}", file=sys.stderr)
        return 2
    if not records:
        print("plot_results.py: error: no records in trials.jsonl", file=sys.stderr)
        return 2
    if args.labels is not None:
        try:
            pattern = re.compile(args.labels)
        except re.error as error:
            print(f"plot_results.py: error: --labels = {args.labels} is invalid: {error}", file=sys.stderr)
            return 2
        config = dict(config, planners=[e for e in config["planners"] if pattern.search(e.get("label", e["planner"]))])
        records = [r for r in records if pattern.search(r["label"])]
        if not records:
            labels = sorted({e.get("label", e["planner"]) for e in load_study(args.dir)[0]["planners"]})
            print(f"plot_results.py: error: --labels = {args.labels} is invalid: it matches no entry; the entries: "
                  + ", ".join(labels), file=sys.stderr)
            return 2
    keys = args.by or swept_keys(config)
    known = {k for e in config["planners"] for k in e.get("params", {})} | {k for r in records for k in r.get("params", {})}
    for key in keys:
        if key not in known or key == "seed":
            print(f"plot_results.py: error: --by = {key} is invalid: expected a params key of the study: "
                  + ", ".join(sorted(known - {"seed"})), file=sys.stderr)
            return 2
    out = args.out or os.path.join(args.dir, "figures")
    os.makedirs(out, exist_ok=True)
    written = []
    if config["env"] == "sailing":
        for metric, ylabel, name in [("total_reward", "total reward", "reward_vs_distance.png"),
                                     ("reef_steps", "reef steps", "reef_vs_distance.png")]:
            plot_metric(config, records, metric, ylabel, os.path.join(out, name), args.window)
            written.append(name)
        for key in keys:
            name = f"by_{key}.png"
            plot_by_key(config, records, key, os.path.join(out, name))
            written.append(name)
        if plot_sailing_episode(args.dir, os.path.join(out, "sailing_episode.png"), args.episode_label,
                                args.episode_trial):
            written.append("sailing_episode.png")
    elif plot_tunnel_paths(args.dir, records, os.path.join(out, "tunnel_paths.png")):
        written.append("tunnel_paths.png")
    for name in written:
        print(os.path.join(out, name))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
