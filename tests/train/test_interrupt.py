"""A training run killed at any moment resumes from its last complete checkpoint; SIGINT saves."""

import json
import signal
import subprocess
import sys
import time
import zipfile

import pytest

from train.__main__ import main


def _start(tmp_path, hp, timesteps):
    cmd = [sys.executable, "-m", "train", "train", "--algo", "ppo", "--timesteps", str(timesteps),
           "--hyperparams", hp, "--out", str(tmp_path), "--name", "run", "--eval-freq", "0",
           "--checkpoint-freq", "64", "--no-progress", "--scenario", "paper-sawtooth-ceiling"]
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def _wait_for(path, proc, timeout=120.0):
    t0 = time.time()
    while not path.is_file():
        if proc.poll() is not None:
            raise AssertionError(f"training exited early: {proc.stderr.read().decode()[-2000:]}")
        if time.time() - t0 > timeout:
            raise AssertionError("no checkpoint written in time")
        time.sleep(0.2)


def _checkpoint_steps(path) -> int:
    with zipfile.ZipFile(path) as z:  # a complete checkpoint is a valid zip with its data
        return int(json.loads(z.read("data"))["num_timesteps"])


def _wait_for_steps(path, proc, minimum, timeout=120.0):
    """Wait until the checkpoint at ``path`` holds at least ``minimum`` timesteps. Checkpoints
    are written to a temporary file and renamed (train.run_folder.atomic_save), so reading one
    while training goes on sees either the previous or the new one, complete."""
    _wait_for(path, proc, timeout)
    t0 = time.time()
    while _checkpoint_steps(path) < minimum:
        if proc.poll() is not None:
            raise AssertionError(f"training exited early: {proc.stderr.read().decode()[-2000:]}")
        if time.time() - t0 > timeout:
            raise AssertionError(f"no checkpoint of {minimum} steps written in time")
        time.sleep(0.05)


@pytest.mark.slow
def test_sigkill_then_resume_from_last_checkpoint(tmp_path, tiny_hp):
    proc = _start(tmp_path, tiny_hp("ppo"), 100_000)
    ckpt = tmp_path / "run" / "checkpoints" / "last.zip"
    # let it run on past two more checkpoints (each overwriting the last), then kill it at
    # whatever moment it has reached: possibly while it writes the next one
    _wait_for_steps(ckpt, proc, 192)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    steps = _checkpoint_steps(ckpt)  # still a complete checkpoint, at a checkpoint boundary
    assert steps >= 192 and steps % 64 == 0
    target = steps + 128
    main(["train", "--resume", str(tmp_path / "run"), "--timesteps", str(target),
          "--no-progress"])
    record = json.loads((tmp_path / "run" / "model.json").read_text())
    assert record["timesteps"] == target


@pytest.mark.slow
@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_sigint_stops_cleanly_after_saving(tmp_path, tiny_hp):
    proc = _start(tmp_path, tiny_hp("ppo"), 100_000)
    _wait_for(tmp_path / "run" / "checkpoints" / "last.zip", proc)
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=60) == 0
    record = json.loads((tmp_path / "run" / "model.json").read_text())
    assert record["interrupted"] is True and 0 < record["timesteps"] < 100_000
    assert (tmp_path / "run" / "model.zip").is_file()
