"""aags.run_experiment against the command line's `aags experiment` on the smoke study."""
import json
import subprocess
import sys

import pytest

import aags
from conftest import SOURCE_DIR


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


def test_run_experiment_names_its_keywords(tmp_path):
    """Messages name the keyword arguments (out_dir, resume, shard, threads), not CLI flags."""
    config = json.loads((SOURCE_DIR / "configs" / "smoke.json").read_text())
    with pytest.raises(ValueError, match=r"^threads = 5000 is invalid"):
        aags.run_experiment(config, str(tmp_path / "a"), threads=5000)
    with pytest.raises(ValueError, match=r"^shard = 3/3 is invalid"):
        aags.run_experiment(config, str(tmp_path / "a"), shard="3/3")
    config["trials"] = 1
    aags.run_experiment(config, str(tmp_path / "a"))
    with pytest.raises(aags.InvalidArgument, match=r"^out_dir = .* use resume or another directory"):
        aags.run_experiment(config, str(tmp_path / "a"))
    config["master_seed"] += 1
    with pytest.raises(ValueError, match=r"^resume = .*differs from the given config"):
        aags.run_experiment(config, str(tmp_path / "a"), resume=True)


# A file-size limit (RLIMIT_FSIZE) stands in for a full disk, as in the C++ CLI tests; the
# study runs in a child interpreter so that the limit does not reach this one.
FULL_DISK_CHILD = r"""
import json, resource, signal, sys
import aags
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
soft, hard = resource.getrlimit(resource.RLIMIT_FSIZE)
resource.setrlimit(resource.RLIMIT_FSIZE, (2000, hard))  # config.json and two records fit
try:
    aags.run_experiment(json.loads(sys.argv[1]), sys.argv[2], threads=1)
except OSError as error:
    print("OSError", type(error).__name__, isinstance(error, ValueError), error)
else:
    print("no error")
"""


def test_an_unwritable_record_is_an_oserror(tmp_path):
    config = (SOURCE_DIR / "configs" / "smoke.json").read_text()
    out = tmp_path / "limited"
    child = subprocess.run([sys.executable, "-c", FULL_DISK_CHILD, config, str(out)],
                           capture_output=True, text=True, timeout=300)
    assert child.returncode == 0, child.stderr
    assert child.stdout.startswith("OSError IoError False out_dir = " + str(out) + " is invalid: cannot append to "), \
        child.stdout
    assert "File too large" in child.stdout
    assert issubclass(aags.IoError, OSError) and not issubclass(aags.IoError, ValueError)
