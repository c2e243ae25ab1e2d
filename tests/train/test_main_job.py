"""`python -m train --quick`: the whole main-job pipeline, end to end."""

import json
import subprocess
import sys

import pytest


@pytest.mark.slow
def test_quick_main_job_writes_the_comparison(tmp_path):
    out = tmp_path / "main"
    proc = subprocess.run([sys.executable, "-m", "train", "--quick", "--out", str(out)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    records = json.loads((out / "results.json").read_text())
    policies = {r["policy"] for r in records}
    scenarios = {r["scenario"] for r in records}
    assert policies == {"pid", "ppo"}
    assert scenarios == {"paper-sawtooth-ceiling", "paper-pulse-floor", "wall-sawtooth",
                         "wall-pulse"}
    pid_ok = {r["scenario"]: r["metrics"]["success"] for r in records if r["policy"] == "pid"}
    assert pid_ok["paper-sawtooth-ceiling"] and pid_ok["paper-pulse-floor"]
    assert "| pid |" in proc.stdout and "| ppo |" in proc.stdout
    assert (out / "results.csv").is_file() and (out / "comparison.md").is_file()
    assert (out / "learning_curve.png").stat().st_size > 1000
    assert (out / "ppo" / "model.zip").is_file() and (out / "ppo" / "config.json").is_file()
