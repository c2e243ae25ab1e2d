"""`benchmarks/bench_env.py --json` writes the keys BENCHMARKS.md names, and
its ratios agree with its own figures (no speed is judged here: BENCHMARKS.md)."""

import json
import math
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: the keys BENCHMARKS.md names; ``ppo_fps`` is left out by --quick (no PPO)
KEYS = ("cartpole_steps_per_s", "steps_per_s", "ratio_vs_cartpole", "steps_per_s_chain",
        "steps_per_s_pulse", "step_cost_ratio_long_path", "reset_ms", "reset_ms_long_path",
        "async2_speedup")


def test_bench_env_quick_writes_the_named_keys(tmp_path):
    out = tmp_path / "bench.json"
    subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_env.py"), "--quick",
                    "--json", str(out)], check=True, capture_output=True, timeout=300)
    d = json.loads(out.read_text())
    for key in KEYS:
        assert isinstance(d[key], float | int) and math.isfinite(d[key]) and d[key] > 0, key
    # each ratio is the median of per-repetition (paired) ratios, not the quotient of the
    # medians: on a loaded machine they can differ by tens of per cent, while a ratio taken the
    # wrong way round would be off by 20-100x (CartPole's and the async ratios)
    for ratio, num, den in (("ratio_vs_cartpole", "steps_per_s", "cartpole_steps_per_s"),
                            ("ratio_chain_vs_cartpole", "steps_per_s_chain",
                             "cartpole_steps_per_s"),
                            ("async2_speedup", "async2_steps_per_s", "async2_single_steps_per_s"),
                            ("step_cost_ratio_long_path", "steps_per_s", "steps_per_s_long_path"),
                            ("step_cost_ratio_cylinder", "steps_per_s_cylinder_flat",
                             "steps_per_s_cylinder")):
        assert 0.5 < d[ratio] / (d[num] / d[den]) < 2.0, ratio
