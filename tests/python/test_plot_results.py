"""scripts/plot_results.py: the moving average against a hand computation, and the figures of
a hand-made study directory. Needs only Debian's matplotlib and numpy."""
import importlib.util
import json
import math
import pathlib
import subprocess
import sys

import pytest

SCRIPT = pathlib.Path(__file__).resolve().parents[2] / "scripts" / "plot_results.py"


def load_script():
    spec = importlib.util.spec_from_file_location("plot_results", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_moving_average_matches_hand_computation():
    plot = load_script()
    # Sorted by x: (1, 10), (2, 20), (3, 30); windows of 2: centres 1.5, 2.5; means 15, 25;
    # sd of {10, 20} (ddof 1) = 7.0711, half-width 1.96 * 7.0711 / sqrt(2) = 9.8.
    centres, means, halves = plot.moving_average([3, 1, 2], [30, 10, 20], 2)
    assert list(centres) == [1.5, 2.5]
    assert list(means) == [15.0, 25.0]
    assert halves == pytest.approx([9.8, 9.8], rel=1e-12)


def write_study(directory):
    planners = [{"label": "UCT", "planner": "uct", "params": {}},
                {"label": "GBOP", "planner": "gbop", "params": {}},
                {"label": "AAGS alpha=0", "planner": "aags", "params": {"alpha": 0}},
                {"label": "AAGS alpha=1", "planner": "aags", "params": {"alpha": 1}}]
    config = {"env": "sailing", "env_config": {"size": 6}, "trials": 12, "steps": 3, "master_seed": 1,
              "planners": planners}
    (directory / "config.json").write_text(json.dumps(config))
    with open(directory / "trials.jsonl", "w") as f:
        for trial in range(12):
            for j, p in enumerate(planners):
                f.write(json.dumps({"label": p["label"], "planner": p["planner"], "params": p["params"],
                                    "trial": trial, "initial_distance": float(trial), "total_reward": 10.0 * trial + j,
                                    "reef_steps": trial % 3}) + "\n")
        f.write('{"label": "UCT", "tri')  # a partial last line (a run in flight) is ignored
    (directory / "episodes").mkdir()
    states = [{"x": x, "y": 2, "heading": 6, "wind": "0123456701234567012345670123456701234567"[:36]} for x in (1, 2, 3, 4)]
    trace = {"env": "sailing", "label": "UCT", "trial": 0, "width": 6, "height": 6, "goal": [4, 4], "start": [1, 2, 6],
             "states": states, "actions": [0, 0, 0], "rewards": [-1.0, -1.0, -1.0]}
    (directory / "episodes" / "trial-0_UCT.json").write_text(json.dumps(trace))


def test_figures_of_a_hand_made_study(tmp_path):
    write_study(tmp_path)
    config = json.loads((tmp_path / "config.json").read_text())
    assert load_script().aags_panel_title(config) == "(b) AAGS per alpha"
    result = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path)], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    names = sorted(pathlib.Path(line).name for line in result.stdout.split())
    # by_alpha.png: the AAGS entries sweep alpha
    assert names == ["by_alpha.png", "reef_vs_distance.png", "reward_vs_distance.png", "sailing_episode.png"]
    for name in names:
        data = (tmp_path / "figures" / name).read_bytes()
        assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 10_000


def test_labels_keep_only_the_matching_entries(tmp_path):
    write_study(tmp_path)
    result = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path), "--labels", "^(UCT|AAGS alpha=1)$",
                             "--out", str(tmp_path / "some")], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    # one AAGS entry left: alpha is no longer swept, so no by_alpha.png
    names = sorted(pathlib.Path(line).name for line in result.stdout.split())
    assert names == ["reef_vs_distance.png", "reward_vs_distance.png", "sailing_episode.png"]
    bad = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path), "--labels", "^PPO$"], capture_output=True,
                         text=True, check=False)
    assert bad.returncode == 2
    assert "--labels = ^PPO$ is invalid: it matches no entry; the entries: AAGS alpha=0, AAGS alpha=1, GBOP, UCT" in bad.stderr


def budget_study():
    """UCT and AAGS alpha=0 swept over budget {100, 1000}, GBOP without a budget in its params."""
    planners = [{"label": "UCT budget=100", "planner": "uct", "params": {"budget": 100}},
                {"label": "UCT budget=1000", "planner": "uct", "params": {"budget": 1000}},
                {"label": "GBOP", "planner": "gbop", "params": {}},
                {"label": "AAGS alpha=0 budget=100", "planner": "aags", "params": {"alpha": 0, "budget": 100}},
                {"label": "AAGS alpha=0 budget=1000", "planner": "aags", "params": {"alpha": 0, "budget": 1000}}]
    config = {"env": "sailing", "env_config": {"size": 6}, "trials": 4, "steps": 3, "master_seed": 1,
              "planners": planners}
    records = []
    for trial in range(4):
        for j, p in enumerate(planners):
            records.append({"label": p["label"], "planner": p["planner"], "params": p["params"], "trial": trial,
                            "initial_distance": float(trial), "total_reward": 10.0 * j + trial,
                            "reef_steps": j % 2})
    return config, records


def test_swept_keys_and_series_of_a_budget_sweep():
    plot = load_script()
    config, records = budget_study()
    assert plot.swept_keys(config) == ["budget"]  # alpha is 0 everywhere: not swept
    assert plot.swept_keys(config, planners=("aags",)) == ["budget"]
    assert plot.aags_panel_title(config) == "(b) AAGS per budget"  # not "per alpha"
    series = plot.series_by_key(config, records, "budget")
    assert [name for name, _ in series] == ["UCT", "GBOP", "AAGS alpha=0"]
    assert [value for value, _ in series[0][1]] == [100, 1000]
    assert [value for value, _ in series[1][1]] == [None]  # a level line: no budget given
    # UCT at budget 1000 (entry 1): rewards 10 + trial, mean 11.5.
    assert sum(r["total_reward"] for r in series[0][1][1][1]) / 4 == 11.5


def test_figures_of_a_budget_sweep(tmp_path):
    config, records = budget_study()
    (tmp_path / "config.json").write_text(json.dumps(config))
    (tmp_path / "trials.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
    result = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path)], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    names = sorted(pathlib.Path(line).name for line in result.stdout.split())
    assert names == ["by_budget.png", "reef_vs_distance.png", "reward_vs_distance.png"]
    assert (tmp_path / "figures" / "by_budget.png").read_bytes().startswith(b"\x89PNG")
    bad = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path), "--by", "budgte"], capture_output=True,
                         text=True, check=False)
    assert bad.returncode == 2
    assert "--by = budgte is invalid: expected a params key of the study: alpha, budget" in bad.stderr


def test_tunnel_path_families_split_by_everything_but_alpha_and_horizon():
    params = {
        "AAGS paper alpha=1 D=10": {"alpha": 1, "horizon": 10, "budget": 500, "seed": 4},
        "AAGS paper alpha=0 D=100": {"alpha": 0, "horizon": 100, "budget": 500, "seed": 9},
        "AAGS sampled alpha=1 D=10": {"alpha": 1, "horizon": 10, "budget": 500, "node_bound": "sampled"},
        "AAGS sampled alpha=0 D=10": {"alpha": 0, "horizon": 10, "budget": 500, "node_bound": "sampled"},
    }
    plot_results = load_script()
    family_of, names = plot_results.path_families(params)
    assert names == ["AAGS paper", "AAGS sampled"]
    assert [family_of[label] for label in params] == [0, 0, 1, 1]
    one = {k: v for k, v in params.items() if "paper" in k}
    assert plot_results.path_families(one) == ({k: 0 for k in one}, [""])


def test_missing_directory_is_an_error(tmp_path):
    result = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path / "none")], capture_output=True, text=True,
                            check=False)
    assert result.returncode == 2
    assert "error" in result.stderr
