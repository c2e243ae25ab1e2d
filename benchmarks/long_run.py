"""Long run of the default env: resident-memory growth and steps/s over time.

    python benchmarks/long_run.py [--steps 1000000] [--chunks 20] [--json FILE] [--env-id ID]

Steps ``VortexSawtooth-v0`` (default config) with random actions, resetting ended episodes, and
prints one row per chunk: steps so far, the chunk's steps/s, resident memory (VmRSS) and its
growth since the end of the first chunk (which holds the one-off caches and allocator pools).
The targets: memory growth < 50 MB over the run, and no slowdown (the last chunks' steps/s
within the noise of the first ones'; on a shared machine compare against ``cartpole_steps_per_s``
of the same moment if in doubt). A 1,000,000-step run takes ~1.5-3 min.
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import sys
import time
from pathlib import Path

import gymnasium as gym

import vortex_env  # noqa: F401  (registers the ids)

MEMORY_TARGET_MB = 50.0


def rss_mb() -> float:
    """Current resident set size [MB] (VmRSS of /proc/self/status; ru_maxrss elsewhere)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main(argv: list[str] | None = None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=1_000_000, help="env steps in all")
    ap.add_argument("--chunks", type=int, default=20, help="rows of the table")
    ap.add_argument("--env-id", default="vortex_env:VortexSawtooth-v0")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", metavar="FILE", help="write the figures to FILE")
    args = ap.parse_args(argv)
    if args.steps < args.chunks or args.chunks < 2:
        ap.error("need --chunks >= 2 and --steps >= --chunks")

    env = gym.make(args.env_id)
    env.reset(seed=args.seed)
    env.action_space.seed(args.seed)
    # a pool of random actions, cycled: drawing them is not part of the env's cost
    pool = [env.action_space.sample() for _ in range(10_007)]
    chunk = args.steps // args.chunks
    rss0 = rss_mb()
    rows, episodes, k = [], 0, 0
    t_start = time.perf_counter()
    print(f"{'steps':>10} {'steps/s':>9} {'RSS MB':>8} {'growth MB':>10} {'episodes':>9}")
    for c in range(args.chunks):
        n = chunk if c < args.chunks - 1 else args.steps - chunk * (args.chunks - 1)
        t0 = time.perf_counter()
        for _ in range(n):
            _, _, terminated, truncated, _ = env.step(pool[k])
            k = k + 1 if k < len(pool) - 1 else 0
            if terminated or truncated:
                env.reset()
                episodes += 1
        sps = n / (time.perf_counter() - t0)
        rss = rss_mb()
        rows.append({"steps": chunk * c + n, "steps_per_s": sps, "rss_mb": rss,
                     "episodes": episodes})
        base = rows[0]["rss_mb"]
        print(f"{rows[-1]['steps']:>10,} {sps:>9,.0f} {rss:>8.1f} {rss - base:>10.1f} "
              f"{episodes:>9,}")
        sys.stdout.flush()
    env.close()
    wall = time.perf_counter() - t_start
    q = max(1, args.chunks // 4)
    first = statistics.median(r["steps_per_s"] for r in rows[:q])
    last = statistics.median(r["steps_per_s"] for r in rows[-q:])
    growth = rows[-1]["rss_mb"] - rows[0]["rss_mb"]
    res = {
        "steps": args.steps, "episodes": episodes, "wall_time_s": wall,
        "steps_per_s": args.steps / wall,
        "rss_start_mb": rss0, "rss_after_first_chunk_mb": rows[0]["rss_mb"],
        "rss_end_mb": rows[-1]["rss_mb"], "rss_growth_mb": growth,
        "rss_growth_total_mb": rows[-1]["rss_mb"] - rss0,
        "steps_per_s_first_quarter": first, "steps_per_s_last_quarter": last,
        "slowdown_last_over_first": first / last,
        "chunks": rows,
    }
    print(f"\n{args.steps:,} steps, {episodes:,} episodes in {wall:.0f} s "
          f"({res['steps_per_s']:,.0f} steps/s)")
    print(f"memory growth after the first chunk {growth:.1f} MB (target < {MEMORY_TARGET_MB:g} "
          f"MB: {'met' if growth < MEMORY_TARGET_MB else 'NOT met'}); from the start "
          f"{res['rss_growth_total_mb']:.1f} MB")
    print(f"steps/s first quarter {first:,.0f}, last quarter {last:,.0f} "
          f"(time per step last/first {first / last:.2f})")
    if args.json:
        Path(args.json).write_text(json.dumps(res, indent=1) + "\n")
        print(f"wrote {args.json}")
    return res


if __name__ == "__main__":
    main()
