"""The README's quick start is what CI runs."""

from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_ci_runs_the_readme_test_command():
    readme = ROOT / "README.md"
    ci = (ROOT / ".ci" / "run").read_text()
    blocks = readme.read_text().split("```bash")[1:3]
    commands = [b.split("```")[0].strip().splitlines()[-1] for b in blocks]
    assert len(commands) == 2, "the quick start has exactly two commands"
    assert commands[1].endswith("python -m pytest")
    assert commands[1] in ci.splitlines()
    assert commands[0].endswith("python -m train")
    assert all("pip install -c constraints.txt -e " in c for c in commands)
    assert "torch==2.13.0" in (ROOT / "constraints.txt").read_text()
