"""Studies of a user's Python model ("env": "python:MODULE:FACTORY", docs/PYTHON.md "Studies
of your model"): the model is a module written to a temporary directory outside the
repository, found through PYTHONPATH as a user's would be. Both command lines are tested:
build/aags (which hands the command to the package) and `python -m aags` (the package's
own, what pip's `aags` runs).

The truth: the runner's contract that a record is a function of (config, trial, entry) only,
so 1 vs 2 workers, a killed-and-resumed run and two shards merged give the same records as
one uninterrupted run; each trial's start is initial_state(aags.Rng(trial seed)); the
model's own metrics are what its hook computes from the episode (checked against the
episode traces); every bad input is one line naming the key, exit 2, nothing written.
"""
import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest

import aags

MODEL = '''
"""A walk on 0..size: action 1 right, 0 left, the move reversed with probability slip; reward 1
and the end on reaching size."""
import time

FAIL_AT = {fail_at}  # a state whose step raises (the bug a user fixes), or None


class Walk:
    reward_bounds = (0.0, 1.0)

    def __init__(self, size, slip, delay):
        self.size, self.slip, self.delay = size, slip, delay
        self.time_limit = 2 * size

    def initial_state(self, rng):
        return rng.integers(3)

    def actions(self, state):
        return [0, 1]

    def step(self, state, action, rng):
        if self.delay:
            time.sleep(self.delay)
        if FAIL_AT is not None and state == FAIL_AT:
            raise ZeroDivisionError("the walk met state %d" % state)
        move = 1 if action == 1 else -1
        if rng.random() < self.slip:
            move = -move
        nxt = min(max(state + move, 0), self.size)
        return nxt, float(nxt == self.size), nxt == self.size

    def episode_metrics(self, states, actions, rewards, terminal):
        return {{"reached": terminal, "furthest": max(states)}}


def make(size=6, slip=0.2, delay=0.0):
    return Walk(size, slip, delay)


def broken(size=6):
    raise ValueError("no walk of size %d today" % size)


def not_a_model(size=6):
    return 42
'''


def config(**changes):
    study = {"env": "python:walk_model:make", "env_config": {"size": 5}, "trials": 6, "master_seed": 11,
             "planners": [{"label": "UCT", "planner": "uct", "params": {"budget": 40}},
                          {"label": "AAGS a={alpha}", "planner": "aags", "params": {"budget": 40},
                           "sweep": {"alpha": [0, 1]}}]}
    study.update(changes)
    return study


@pytest.fixture
def user(tmp_path, monkeypatch):
    """A user's directory outside the repository: the model module, PYTHONPATH to it."""
    models = tmp_path / "models"
    models.mkdir()
    (models / "walk_model.py").write_text(MODEL.format(fail_at=None))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(models)] + [p for p in sys.path if p]))
    monkeypatch.setenv("PYTHONDONTWRITEBYTECODE", "1")  # a rewritten module is read again
    monkeypatch.syspath_prepend(str(models))
    return tmp_path


@pytest.fixture(params=["build/aags", "python -m aags"])
def aags_command(request, cli):
    return [cli] if request.param == "build/aags" else [sys.executable, "-m", "aags"]


def run(command, *args, check=True, **kwargs):
    result = subprocess.run(list(command) + [str(a) for a in args], capture_output=True, text=True, **kwargs)
    if check:
        assert result.returncode == 0, result.stderr
    return result


def records(directory):
    """The records without their one timing field, in a canonical order."""
    out = []
    for line in (pathlib.Path(directory) / "trials.jsonl").read_text().splitlines():
        record = json.loads(line)
        record.pop("decision_seconds")
        out.append(json.dumps(record, sort_keys=True))
    return sorted(out)


def write_config(directory, study):
    path = pathlib.Path(directory) / "study.json"
    path.write_text(json.dumps(study))
    return path


def test_workers_shards_and_merge_give_one_run_s_records(user, aags_command):
    study = write_config(user, config())
    run(aags_command, "experiment", study, "--out", user / "one", "--threads", 1, "--quiet")
    run(aags_command, "experiment", study, "--out", user / "two", "--threads", 2, "--quiet")
    single = records(user / "one")
    assert len(single) == 6 * 3
    assert records(user / "two") == single
    for shard in (0, 1):
        run(aags_command, "experiment", study, "--out", user / f"shard{shard}", "--shard", f"{shard}/2",
            "--threads", 2, "--quiet")
    run(aags_command, "merge", user / "merged", user / "shard0", user / "shard1")
    assert records(user / "merged") == single
    saved = json.loads((user / "one" / "config.json").read_text())
    assert saved["env"] == "python:walk_model:make" and saved["env_config"] == {"size": 5}


def test_starts_and_model_metrics_follow_the_seeds_and_the_episode(user, cli):
    study = write_config(user, config(trials=4))
    run([cli], "experiment", study, "--out", user / "out", "--threads", 2, "--record-episodes", "--quiet")
    for line in (user / "out" / "trials.jsonl").read_text().splitlines():
        record = json.loads(line)
        # The trial's start: initial_state(rng) with rng = aags.Rng(trial seed).
        assert record["start"] == aags.Rng(record["seeds"]["trial"]).integers(3)
        slug = "UCT" if record["label"] == "UCT" else record["label"].replace(" ", "_").replace("=", "_")
        trace = json.loads((user / "out" / "episodes" / f"trial-{record['trial']}_{slug}.json").read_text())
        assert trace["states"][0] == record["start"] and len(trace["actions"]) == record["steps"]
        # The hook's metrics, recomputed from the trace; no positions, so no reef or distances.
        assert record["model_metrics"] == {"reached": record["terminal"], "furthest": max(trace["states"])}
        assert record["terminal"] == (trace["states"][-1] == 5)
        assert record["total_reward"] == sum(trace["rewards"])
        assert "reef_steps" not in record and record["goal"] is None


def test_a_killed_run_resumes_to_the_uninterrupted_records(user, cli):
    study = write_config(user, config(trials=4, env_config={"size": 5, "delay": 0.002}))
    run([cli], "experiment", study, "--out", user / "whole", "--threads", 2, "--quiet")
    out = user / "killed"
    process = subprocess.Popen([cli, "experiment", str(study), "--out", str(out), "--threads", "2", "--quiet"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    trials = out / "trials.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (trials.exists() and len(trials.read_text().splitlines()) >= 2):
        time.sleep(0.01)
    workers = pathlib.Path(f"/proc/{process.pid}/task/{process.pid}/children").read_text().split()
    process.send_signal(signal.SIGKILL)
    process.wait()
    done = len(trials.read_text().splitlines())
    assert 2 <= done < 12, done  # killed mid-run
    # The workers die with their parent (else they would go on writing into the study).
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline and any(pathlib.Path(f"/proc/{pid}").exists() for pid in workers):
        time.sleep(0.01)
    assert len(workers) == 2 and not any(pathlib.Path(f"/proc/{pid}").exists() for pid in workers)
    resumed = run([cli], "experiment", study, "--out", out, "--threads", 2, "--resume", "--quiet")
    summary = json.loads(resumed.stdout)
    assert summary["skipped"] >= done - 1 and summary["skipped"] + summary["run"] == 12
    assert records(out) == records(user / "whole")


def test_a_model_error_names_the_trial_and_resume_continues_after_the_fix(user, cli):
    study = write_config(user, config(trials=4))
    run([cli], "experiment", study, "--out", user / "whole", "--quiet")
    models = user / "models" / "walk_model.py"
    models.write_text(MODEL.format(fail_at=4))  # the bug: the walk fails on reaching 4
    out = user / "out"
    failed = run([cli], "experiment", study, "--out", out, "--threads", 2, "--quiet", check=False)
    assert failed.returncode == 2, failed.stderr
    assert failed.stdout == ""
    first = failed.stderr.splitlines()[0]
    assert first.startswith("aags: error: trial ") and 'entry "' in first, first
    assert "the model python:walk_model:make raised ZeroDivisionError: the walk met state 4" in first
    assert "Traceback (most recent call last):" in failed.stderr and "walk_model.py" in failed.stderr
    for line in (out / "trials.jsonl").read_text().splitlines():  # no record of a failed job
        record = json.loads(line)
        assert 4 not in [record["start"]] and record["model_metrics"]["furthest"] < 4
    models.write_text(MODEL.format(fail_at=None))  # fixed
    run([cli], "experiment", study, "--out", out, "--threads", 2, "--resume", "--quiet")
    assert records(out) == records(user / "whole")


@pytest.mark.parametrize("changes, message", [
    ({"env": "python:no_such_module:make"},
     "env = python:no_such_module:make is invalid: module no_such_module does not import: ModuleNotFoundError: "
     "No module named 'no_such_module'"),
    ({"env": "python:walk_model:mkae"}, "env = python:walk_model:mkae is invalid: walk_model ("),
    ({"env": "python:walk_model:broken"},
     "env = python:walk_model:broken is invalid: its factory raised ValueError: no walk of size 5 today"),
    ({"env": "python:walk_model:not_a_model"},
     "env = python:walk_model:not_a_model is invalid: the factory returned 42, not a model: it lacks actions, step, "
     "reward_bounds"),
    ({"env_config": {"sise": 5}},
     'env_config.sise = 5 is invalid: the factory of python:walk_model:make takes no such keyword; it takes: size, '
     'slip, delay (did you mean "size"?)'),
    ({"env": "python:walk_model"}, "env = python:walk_model is invalid: expected python:MODULE:FACTORY"),
    ({"start": [1, 2], "env": "sailing", "env_config": {}}, "start = [1,2] is invalid: only a model named by"),
])
def test_bad_models_are_one_line_exit_2_and_nothing_written(user, aags_command, changes, message):
    study = write_config(user, config(**changes))
    result = run(aags_command, "experiment", study, "--out", user / "out", check=False)
    assert result.returncode == 2, result.stderr
    assert result.stdout == "" and len(result.stderr.splitlines()) == 1, result.stderr
    assert result.stderr.startswith("aags: error: " + message), result.stderr
    assert not (user / "out").exists()


def test_report_shows_the_model_s_metrics_and_no_reef(user, cli):
    study = write_config(user, config(trials=5))
    run([cli], "experiment", study, "--out", user / "out", "--quiet")
    table = run([cli], "report", user / "out").stdout
    header = table.splitlines()[0]
    for column in ("terminal rate [95% CI]", "furthest [95% CI]", "reached [95% CI]", "reached - UCT"):
        assert column in header, header
    assert "reef" not in table
    summary = json.loads(run([cli], "report", user / "out", "--json").stdout)
    by_label = {}
    for line in (user / "out" / "trials.jsonl").read_text().splitlines():
        record = json.loads(line)
        by_label.setdefault(record["label"], []).append(record)
    for entry in summary["entries"]:
        mine = by_label[entry["label"]]
        reached = sum(r["model_metrics"]["reached"] for r in mine) / len(mine)
        furthest = sum(r["model_metrics"]["furthest"] for r in mine) / len(mine)
        assert entry["model_reached"]["mean"] == pytest.approx(reached)
        assert entry["model_furthest"]["mean"] == pytest.approx(furthest)
        assert entry["terminal_rate"]["mean"] == pytest.approx(reached)  # the walk ends exactly on reaching
        assert "reef_steps" not in entry
    run([cli], "report", user / "out", "--csv")
    csv_header = (user / "out" / "summary.csv").read_text().splitlines()[0]
    assert "model_reached_mean" in csv_header and "model_furthest_diff_mean" in csv_header and "reef" not in csv_header


def test_run_experiment_takes_the_factory_itself(user, cli):
    import walk_model
    study = config(trials=3)
    run([cli], "experiment", write_config(user, study), "--out", user / "cli", "--quiet")
    result = aags.run_experiment(dict(study, env=walk_model.make), str(user / "py"), threads=2)
    assert result["jobs_run"] == 9
    assert records(user / "py") == records(user / "cli")
    assert json.loads((user / "py" / "config.json").read_text())["env"] == "python:walk_model:make"
    with pytest.raises(aags.InvalidArgument, match="module-level function or class"):
        aags.run_experiment(dict(study, env=lambda: walk_model.make()), str(user / "lambda"))
    assert not (user / "lambda").exists()


def test_grid_reports_show_success_and_sailing_reef_steps(tmp_path, cli):
    grid = {"env": "grid_world", "env_config": {"size": 6, "slip_prob": 0.1}, "trials": 4, "master_seed": 1, "steps": 20,
            "planners": [{"label": "UCT", "planner": "uct", "params": {"budget": 100}}]}
    run([cli], "experiment", json.dumps(grid), "--out", tmp_path / "grid", "--quiet")
    table = run([cli], "report", tmp_path / "grid").stdout
    header = table.splitlines()[0]
    for column in ("success rate [95% CI]", "terminal rate [95% CI]", "steps to goal [95% CI]"):
        assert column in header, header
    assert "reef" not in table
    summary = json.loads(run([cli], "report", tmp_path / "grid", "--json").stdout)["entries"][0]
    rows = [json.loads(line) for line in (tmp_path / "grid" / "trials.jsonl").read_text().splitlines()]
    reached = [r["first_step_at_goal"] for r in rows if r["first_step_at_goal"] is not None]
    assert summary["success_rate"]["mean"] == pytest.approx(len(reached) / len(rows))
    if reached:
        assert summary["steps_to_goal"]["mean"] == pytest.approx(sum(reached) / len(reached))
    sailing = {"env": "sailing", "trials": 2, "master_seed": 1, "steps": 5,
               "planners": [{"label": "UCT", "planner": "uct", "params": {"budget": 50}}]}
    run([cli], "experiment", json.dumps(sailing), "--out", tmp_path / "sailing", "--quiet")
    header = run([cli], "report", tmp_path / "sailing").stdout.splitlines()[0]
    assert "reef steps [95% CI]" in header and "success" not in header


def test_ctrl_c_lets_the_workers_finish_their_jobs_and_resume_runs_the_rest(user, cli):
    study = write_config(user, config(trials=4, env_config={"size": 5, "delay": 0.002}))
    run([cli], "experiment", study, "--out", user / "whole", "--threads", 2, "--quiet")
    out = user / "interrupted"
    # Ctrl-C at a terminal: SIGINT to the whole process group (the run and its workers).
    process = subprocess.Popen([cli, "experiment", str(study), "--out", str(out), "--threads", "2", "--quiet"],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    trials = out / "trials.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not (trials.exists() and len(trials.read_text().splitlines()) >= 2):
        time.sleep(0.01)
    os.killpg(process.pid, signal.SIGINT)
    stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 130, stderr
    summary = json.loads(stdout)
    assert summary["interrupted"] is True and summary["run"] < 12
    text = trials.read_text()
    assert text.endswith("\n") and len(text.splitlines()) == summary["run"]  # every job in flight finished whole
    run([cli], "experiment", study, "--out", out, "--threads", 2, "--resume", "--quiet")
    assert records(out) == records(user / "whole")
