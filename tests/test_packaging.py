"""The sdist and the wheel, as users install them: the wheel carries every module, the shipped
models (``models/`` of the repository, as ``train/models/``), the hyperparameter and grid files.

CI (``.ci/run``) installs the wheel into a fresh venv and runs it from outside the clone.
"""

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("vortex_env", "baselines", "train")
#: the wheel's size bound [bytes] (the wheel is 3.3 MB, most of it the models)
MAX_WHEEL_BYTES = 5_000_000
_NOT_SOURCE = shutil.ignore_patterns(".venv", ".git", "runs", "build", "dist", "*.egg-info",
                                     "__pycache__", ".pytest_cache", ".hypothesis", ".ruff_cache")


def test_the_wheel_carries_every_module_and_the_shipped_models(tmp_path):
    src = tmp_path / "src"  # a copy: the build's files stay out of the clone
    shutil.copytree(ROOT, src, ignore=_NOT_SOURCE)
    subprocess.run([sys.executable, "-m", "build", "--no-isolation", "--outdir",
                    str(tmp_path / "dist"), str(src)], check=True, capture_output=True)
    wheel, = (tmp_path / "dist").glob("*.whl")
    sdist, = (tmp_path / "dist").glob("*.tar.gz")  # the wheel was built from it
    names = set(zipfile.ZipFile(wheel).namelist())
    expected = {p.relative_to(ROOT).as_posix() for pkg in PACKAGES
                for p in (ROOT / pkg).rglob("*") if p.suffix in (".py", ".yaml")}
    expected |= {f"train/models/{p.name}" for p in (ROOT / "models").iterdir()}
    assert {f"train/models/{n}.{ext}" for n in ("ppo_default", "residual_default")
            for ext in ("zip", "vecnormalize.pkl", "json")} <= expected
    assert not expected - names, f"not in the wheel: {sorted(expected - names)}"
    assert not any(n.startswith(("models/", "tests/")) for n in names)  # no stray top level
    assert wheel.stat().st_size < MAX_WHEEL_BYTES, wheel.stat().st_size
    assert sdist.stat().st_size > 0


def test_ci_smoke_runs_the_installed_wheel_outside_the_clone():
    ci = (ROOT / ".ci" / "run").read_text()
    after_tests = ci.split("&& python -m pytest", 1)[1]  # after the README's test command
    for step in ("python -m build", "pip install -c", ".whl", 'cd "$smoke"',
                 "vortex_env:VortexSawtooth-v0", "vortex_env:VortexPulse-v0",
                 "python -m train evaluate --policy ppo_default --episodes 1",
                 "python -m train --quick"):
        assert step in after_tests, step
