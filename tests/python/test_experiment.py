"""aags.run_experiment against the command line's `aags experiment` on the smoke study."""
import json
import subprocess

import pytest

import aags
from conftest import SOURCE_DIR

pytestmark = pytest.mark.skipif(not hasattr(aags, "run_experiment"),
                                reason="module built without the experiment runner")


def without_timing(record):
    record = dict(record)
    record.pop("decision_seconds", None)
    return record


def key(record):
    return (record["trial"], record["label"])


def test_run_experiment_matches_the_cli(cli, tmp_path):
    config_path = SOURCE_DIR / "configs" / "smoke.json"
    config = json.loads(config_path.read_text())
    result = aags.run_experiment(config, str(tmp_path / "python"), threads=2)
    assert result["jobs_run"] == result["jobs_total"] == len(result["records"]) > 0

    run = subprocess.run([cli, "experiment", str(config_path), "--out", str(tmp_path / "cli"), "--threads", "1"],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    lines = (tmp_path / "cli" / "trials.jsonl").read_text().splitlines()
    cli_records = sorted((without_timing(json.loads(line)) for line in lines), key=key)
    assert sorted(map(without_timing, result["records"]), key=key) == cli_records

    # Resuming a finished study runs nothing.
    again = aags.run_experiment(config, str(tmp_path / "python"), resume=True)
    assert again["jobs_run"] == 0 and again["jobs_skipped"] == again["jobs_total"]


def test_run_experiment_bad_config(tmp_path):
    with pytest.raises(ValueError):
        aags.run_experiment({"env": "sailing", "trials": -1}, str(tmp_path))
