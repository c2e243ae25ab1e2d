"""The documentation says what the code does: docs/API.md's lists of env ids, scenarios, keyword
arguments, observation entries, ``info`` keys, reset options, command-line options, metrics and
model-record keys match the code both ways, and every relative link in the docs resolves."""

import dataclasses
import json
import re
from pathlib import Path

import gymnasium as gym
import pytest
from gymnasium.envs.registration import registry

import vortex_env
from vortex_env.config import RewardConfig, TaskConfig
from vortex_env.envs.climb_env import ENV_KEYWORDS
from vortex_env.envs.episode import RESET_OPTIONS
from vortex_env.scenarios import RandomizationConfig, ScenarioConfig

ROOT = Path(__file__).resolve().parent.parent
API = (ROOT / "docs" / "API.md").read_text()
#: the files a reader of the repository has: every relative link in them must resolve
DOC_FILES = [ROOT / "README.md", ROOT / "BENCHMARKS.md", ROOT / "CHANGELOG.md",
             *sorted((ROOT / "docs").glob("*.md"))]


def section(text: str, title: str) -> str:
    """The text under the first heading that contains ``title``, up to the next heading of the
    same or a higher level."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        m = re.match(r"(#+) ", line)
        if m and title in line:
            level = len(m.group(1))
            body = []
            for rest in lines[i + 1:]:
                n = re.match(r"(#+) ", rest)
                if n and len(n.group(1)) <= level:
                    break
                body.append(rest)
            return "\n".join(body)
    raise AssertionError(f"docs/API.md has no heading with {title!r}")


def tables(text: str) -> list[list[str]]:
    """The markdown tables of ``text``, each as its body rows (header and rule dropped)."""
    out, rows = [], []
    for line in text.splitlines() + [""]:
        if line.startswith("|"):
            rows.append(line)
        elif rows:
            out.append(rows[2:])
            rows = []
    return out


def first_column(rows: list[str]) -> set[str]:
    """The backquoted names in the first cell of each row."""
    names = set()
    for row in rows:
        cell = row.strip("|").split(" | ")[0]
        names.update(re.findall(r"`([^`]+)`", cell))
    return names


def test_env_ids_are_the_registered_ones():
    documented = first_column(tables(section(API, "## Environment ids"))[0])
    registered = {k for k in registry if k.startswith("Vortex")}
    assert documented == registered
    for env_id in documented:
        assert f"vortex_env:{env_id}" in API or env_id in API


def test_scenarios_are_the_presets():
    assert first_column(tables(section(API, "### Scenarios"))[0]) == set(vortex_env.SCENARIOS)


def test_keyword_arguments_are_the_env_keywords_and_the_scenario_fields():
    kwargs, task, reward = tables(section(API, "## Keyword arguments"))[:3]
    fields = {f.name for f in dataclasses.fields(ScenarioConfig)}
    assert first_column(kwargs) == fields | set(ENV_KEYWORDS)
    assert first_column(task) == {f.name for f in dataclasses.fields(TaskConfig)}
    assert first_column(reward) == {f.name for f in dataclasses.fields(RewardConfig)}
    randomization = section(API, "## Keyword arguments").split("`randomization=`")[-1]
    for f in dataclasses.fields(RandomizationConfig):
        assert f"`{f.name}`" in randomization, f.name


def test_observation_table_covers_every_entry_once():
    rows = tables(section(API, "## Observation"))[0]
    covered = []
    for row in rows:
        idx = row.strip("|").split(" | ")[0].strip()
        lo, _, hi = idx.partition("-")
        covered.extend(range(int(lo), int(hi or lo) + 1))
    env = gym.make("vortex_env:VortexSawtooth-v0")
    assert covered == list(range(env.observation_space.shape[0]))
    env.close()


def test_info_keys_are_what_reset_and_step_return():
    documented = first_column(tables(section(API, "## `info`"))[0])
    env = gym.make("vortex_env:VortexPulse-v0", randomize=True)
    _, reset_info = env.reset(seed=0, options={"start": "random"})
    env.action_space.seed(0)
    _, _, _, _, info = env.step(env.action_space.sample())
    env.close()
    assert set(info) <= set(reset_info)
    assert documented == set(reset_info) | set(info)
    rows = {r.strip("|").split(" | ")[0].strip("` "): r for r in
            tables(section(API, "## `info`"))[0]}
    for key in documented:
        assert ("reset only" in rows[key]) == (key not in info), key


def test_reset_options_are_the_ones_the_env_reads():
    documented = first_column(tables(section(API, "## Reset"))[0])
    assert documented == set(RESET_OPTIONS)


def _cli():
    from train.__main__ import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    return parser, sub.choices


def _options(parser) -> set[str]:
    return {s for a in parser._actions for s in a.option_strings
            if s.startswith("--") and s != "--help"}


def test_command_line_subcommands_and_options_are_the_parsers():
    parser, subcommands = _cli()
    headings = set(re.findall(r"^### `python -m train ([\w-]+)`", API, flags=re.M))
    assert headings == set(subcommands)
    main = first_column(tables(section(API, "### `python -m train` (the main job)"))[0])
    assert main == _options(parser)
    for name, sub in subcommands.items():
        rows = tables(section(API, f"### `python -m train {name}`"))[0]
        assert first_column(rows) == _options(sub), name


def test_metrics_are_the_results_records():
    from train.evaluate import evaluate

    documented = first_column(tables(section(API, "## Results"))[0])
    records, _ = evaluate("pid", lambda env: __import__("baselines").PIDPolicy(env),
                          "wall-pulse", 1, 0)  # ends at its first corner: ~30 s simulated
    assert {"policy", "scenario", "seed", "metrics"} == set(records[0])
    assert documented == set(records[0]["metrics"])


def test_model_record_keys_are_documented():
    text = section(API, "## Models")
    documented = first_column(tables(text)[0])
    shipped = set()
    for path in (ROOT / "models").glob("*.json"):
        shipped |= set(json.loads(path.read_text()))
    for key in shipped:
        assert f"`{key}`" in text, f"models/*.json key {key!r} is not in docs/API.md"
    writers = (ROOT / "train" / "training.py").read_text() + (ROOT / "train" /
                                                              "imitation.py").read_text()
    for key in documented:
        assert key in shipped or f'"{key}"' in writers, key


def _links(path: Path) -> list[str]:
    text = re.sub(r"```.*?```", "", path.read_text(), flags=re.S)  # not in code blocks
    text = re.sub(r"`[^`\n]*`", "", text)
    return re.findall(r"\]\(([^)\s]+)\)", text)


@pytest.mark.parametrize("path", DOC_FILES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_relative_links_resolve(path):
    for target in _links(path):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue  # a web address or an anchor in the same file
        file = target.split("#", 1)[0]
        assert (path.parent / file).exists(), f"{path.name}: {target} does not resolve"


@pytest.mark.parametrize("path", DOC_FILES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_no_reference_to_a_tracker_the_reader_lacks(path):
    text = path.read_text()
    found = re.findall(r"\bissue \d+\b|\bthe [\w-]+ issue\b|\bthe issue\b", text, flags=re.I)
    assert not found, f"{path.name} refers to {found}: name the file or say what it asked"


_INTERVAL = re.compile(r"^([\[(])(-?[\d.e+-]+), (-?[\d.e+-]+)([\])])")


def _intervals(rows: list[str], column: int) -> dict[str, tuple[str, float, float, str]]:
    """``name -> (left bracket, lo, hi, right bracket)`` of the rows whose cell ``column`` starts
    with a numeric interval such as ``[0, 180]`` or ``(0, 1000]``."""
    out = {}
    for row in rows:
        cells = row.strip("|").split(" | ")
        names = re.findall(r"`([^`]+)`", cells[0])
        m = _INTERVAL.match(cells[column].strip())
        if m and len(names) == 1:
            out[names[0]] = (m.group(1), float(m.group(2)), float(m.group(3)), m.group(4))
    return out


def _check_interval(build, name, interval):
    left, lo, hi, right = interval
    step = max(abs(lo), abs(hi), 1.0) * 1e-3
    for bad in (lo - step, hi + step):
        with pytest.raises(ValueError, match=re.escape(name)):
            build(name, bad)
    if left == "(":
        with pytest.raises(ValueError, match=re.escape(name)):
            build(name, lo)
    else:
        build(name, lo)
    if right == "]":
        build(name, hi)


def test_documented_ranges_are_the_validated_ones():
    """Each numeric range docs/API.md gives for a scenario keyword or a ``task=`` field: the
    values just outside it are rejected (by a ``ValueError`` naming the field) and its closed
    ends are accepted."""
    kwargs, task = tables(section(API, "## Keyword arguments"))[:2]
    scenario_ranges = _intervals(kwargs, 1)
    task_ranges = _intervals(task, 1)
    assert {"inclination_deg", "area_length", "radius", "time_limit_factor"} <= set(scenario_ranges)
    assert {"lost_distance", "finish_radius"} <= set(task_ranges)

    def scenario(name, value):
        extra = {"surface": "cylinder"} if name in ("radius", "area_angle_deg") else {}
        ScenarioConfig(**{name: value, **extra})

    def task_field(name, value):
        TaskConfig(**{name: value})

    for name, interval in scenario_ranges.items():
        _check_interval(scenario, name, interval)
    for name, interval in task_ranges.items():
        if name != "max_advance":  # an integer count: its range is not a float interval
            _check_interval(task_field, name, interval)


def test_command_line_defaults_are_the_parsers():
    """Every ``(default N)`` / ``default N`` docs/API.md gives for a numeric option is the
    parser's default."""
    parser, subcommands = _cli()
    checked = 0
    for title, p in [("### `python -m train` (the main job)", parser),
                     *((f"### `python -m train {n}`", s) for n, s in subcommands.items())]:
        defaults = {s: a.default for a in p._actions for s in a.option_strings}
        for row in tables(section(API, title))[0]:
            cells = row.strip("|").split(" | ")
            m = re.search(r"default (\d[\d,]*)(?![\d.])", cells[1])
            if not m:
                continue
            option = re.findall(r"`([^`]+)`", cells[0])[0]
            value = defaults[option]
            if isinstance(value, list):  # e.g. --net-arch: "default 256 256"
                continue
            if option == "--timesteps" and p is parser:
                from train.main_job import FULL_TIMESTEPS as value  # None in the parser
            assert int(m.group(1).replace(",", "")) == value, (title, option)
            checked += 1
    assert checked >= 10
