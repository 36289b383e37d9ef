"""scripts/run_suite.py and scripts/plot_suite.py on the quick truth suite
(configs/suite-quick.json): real studies on textbook environments through the aags CLI, their
gathered records and reports, a re-run that runs nothing, an added family that runs alone,
and the figures. Needs Debian's matplotlib and numpy."""
import json
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
RUN = ROOT / "scripts" / "run_suite.py"
PLOT = ROOT / "scripts" / "plot_suite.py"
GOALS = ROOT / "scripts" / "suite_goals.py"


def run_suite(spec, out, cli):
    return subprocess.run([sys.executable, str(RUN), str(spec), "--out", str(out), "--aags", cli, "--threads", "2"],
                          capture_output=True, text=True, check=False)


def records(directory):
    return [json.loads(line) for line in (directory / "trials.jsonl").read_text().splitlines()]


def test_quick_suite_records_report_and_figures(tmp_path, cli):
    spec = json.loads((ROOT / "configs" / "suite-quick.json").read_text())
    result = run_suite(ROOT / "configs" / "suite-quick.json", tmp_path, cli)
    assert result.returncode == 0, result.stderr
    for env in spec["environments"]:
        for mode, settings in spec["modes"].items():
            study = tmp_path / f"{env}-{mode}"
            rows = records(study)
            # UCT and GBOP one entry per budget, AAGS one per (alpha, budget).
            entries = len(settings["budgets"]) * (2 + len(spec["alphas"]))
            assert len(rows) == settings["trials"] * entries
            assert len(json.loads((study / "config.json").read_text())["planners"]) == entries
            for r in rows:
                assert 0.0 <= r["regret"] <= 1.0
                assert r["q_star"] <= r["v_star"] + 1e-9
                if mode == "episodes":
                    # (one episode's score may exceed 1: a lucky return beats V*; only its mean cannot)
                    expected = (r["discounted_return"] - r["random_value"]) / (r["v_star"] - r["random_value"])
                    assert abs(r["score"] - expected) < 1e-12
                else:
                    assert "score" not in r
            report = (study / "report.txt").read_text()
            assert "regret [95% CI]" in report
            assert ("score [95% CI]" in report) == (mode == "episodes")
            assert "score - UCT (same budget)" in report or mode == "decisions"

    # A re-run runs nothing and gathers the same records.
    before = (tmp_path / "gambler-decisions" / "trials.jsonl").read_text()
    again = run_suite(ROOT / "configs" / "suite-quick.json", tmp_path, cli)
    assert again.returncode == 0, again.stderr
    assert "0 jobs run" in again.stderr and " 1 jobs run" not in again.stderr
    assert (tmp_path / "gambler-decisions" / "trials.jsonl").read_text() == before

    # One more family (one line) runs alone; the others' records are unchanged.
    spec["planners"].append({"label": "AAGS released", "planner": "aags",
                             "params": {"gamma": 0.95, "horizon": 10, "profile": "released"}})
    bigger = tmp_path / "suite-bigger.json"
    bigger.write_text(json.dumps(spec))
    added = run_suite(bigger, tmp_path, cli)
    assert added.returncode == 0, added.stderr
    rows = records(tmp_path / "gambler-decisions")
    old = [line for line in (tmp_path / "gambler-decisions" / "trials.jsonl").read_text().splitlines()
           if not json.loads(line)["label"].startswith("AAGS released")]
    assert sorted(old) == sorted(before.splitlines())
    assert sum(r["label"].startswith("AAGS released") for r in rows) == 4 * 2 * 2

    plot = subprocess.run([sys.executable, str(PLOT), str(tmp_path), "--split-alpha"], capture_output=True, text=True,
                          check=False)
    assert plot.returncode == 0, plot.stderr
    names = sorted(pathlib.Path(line).name for line in plot.stdout.split())
    assert names == ["suite_optimal.png", "suite_optimal_by_alpha.png", "suite_regret.png", "suite_regret_by_alpha.png",
                     "suite_score.png", "suite_score_by_alpha.png", "suite_summary.csv", "suite_summary.md"]
    for name in [n for n in names if n.endswith(".png")]:
        assert (tmp_path / "figures" / name).stat().st_size > 10000

    # The summary's overall mean is the mean of the per-environment means, computed here from the records.
    summary = (tmp_path / "figures" / "suite_summary.csv").read_text().splitlines()
    header = summary[0].split(",")
    row = next(line for line in summary if line.startswith('regret,decisions,"UCT",100,'))
    cells = dict(zip(header, row.replace('"UCT"', "UCT").split(",")))
    per_env = []
    for env in spec["environments"]:
        values = [r["regret"] for r in records(tmp_path / f"{env}-decisions") if r["label"] == "UCT budget=100"]
        per_env.append(sum(values) / len(values))
        assert abs(float(cells[env]) - per_env[-1]) < 1e-5 * (1 + abs(per_env[-1]))
    overall = sum(per_env) / len(per_env)
    assert abs(float(cells["mean"]) - overall) < 1e-5 * (1 + abs(overall))

    # scripts/suite_goals.py: its paired score difference against UCT, recomputed from the records.
    goals = subprocess.run([sys.executable, str(GOALS), str(tmp_path), "--family", "AAGS paper", "--min-budget", "30"],
                           capture_output=True, text=True, check=False)
    assert goals.returncode == 0, goals.stderr
    per_env = []
    for env in spec["environments"]:
        rows = records(tmp_path / f"{env}-episodes")
        ours = {r["trial"]: r["score"] for r in rows if r["label"] == "AAGS paper alpha=0 budget=100"}
        uct = {r["trial"]: r["score"] for r in rows if r["label"] == "UCT budget=100"}
        per_env.append(sum(ours[t] - uct[t] for t in ours) / len(ours))
    line = next(x for x in goals.stdout.splitlines() if x.startswith("| 0 | UCT |"))
    printed = float(line.split("|")[4].split()[0])  # the budget-100 column, two decimals
    assert abs(printed - sum(per_env) / len(per_env)) <= 0.005 + 1e-9
    assert "## riverswim: share of episodes reaching the last state" in goals.stdout
    unknown = subprocess.run([sys.executable, str(GOALS), str(tmp_path), "--family", "AAGS nothing"],
                             capture_output=True, text=True, check=False)
    assert unknown.returncode != 0 and "no entries of the family 'AAGS nothing'" in unknown.stderr

    # A filter that matches nothing is an error naming it.
    bad = subprocess.run([sys.executable, str(PLOT), str(tmp_path), "--labels", "^nothing$"], capture_output=True,
                         text=True, check=False)
    assert bad.returncode == 2 and "--labels" in bad.stderr


def test_plot_refuses_a_study_without_truth(tmp_path):
    (tmp_path / "config.json").write_text(json.dumps({"env": "sailing", "trials": 1, "planners": []}))
    (tmp_path / "trials.jsonl").write_text(json.dumps({"label": "UCT", "trial": 0, "total_reward": 1.0}) + "\n")
    result = subprocess.run([sys.executable, str(PLOT), str(tmp_path)], capture_output=True, text=True, check=False)
    assert result.returncode == 2
    assert "no record has a score or a regret" in result.stderr
