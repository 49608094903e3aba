"""Generated bad input: hundreds of mutated scenario, pipeline, tuning, suite and
baseline files through the real ``mpf`` CLI.

Each mutation is judged by the loaders first (the same functions the CLI calls): a
file they accept is counted as valid, never as rejected. Every rejected file must make
the CLI exit 2 with one stderr line naming the file and the field (or the line/byte),
with no traceback, no hang, no code run from a YAML tag, and no output folder left.
Hypothesis runs derandomised, so CI sees the same files every time.
"""
from __future__ import annotations

import contextlib
import copy
import dataclasses
import io
import json
import math
import os
import re
import signal
import subprocess
import sys
from collections import Counter
from pathlib import Path

import mujoco
import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mpf.cli import main
from mpf.configio import ConfigError
from mpf.pipeline import PipelineConfig
from mpf.variants import load_pipeline_config
from sim.arenas import build_arena
from sim.regress.baseline import BASELINE_FILE, load_baseline
from sim.regress.suites import SUITES_FILE, load_suite
from sim.scenario import SCENES_DIR, builtin_names, load_scenario, resolve_scenario
from sim.tune.report import DEFAULT_PARAMS
from sim.tune.space import load_space
from sim.world import World

REPO = Path(__file__).resolve().parents[1]
MARKER = "fuzz_tag_executed"
"""A YAML tag payload would create this file in the working folder if it ever ran."""
EXAMPLE_TIMEOUT_S = 30
FIELD = r"[A-Za-z_][\w-]*(?:\[\d+\]|\.[\w-]+)*"
WHERE = re.compile(rf"(?:{FIELD}: |invalid YAML at line \d+: |not valid UTF-8 \(byte \d+\)|"
                   r"expected a mapping|invalid YAML: nested too deeply)")


# --- a YAML writer that can also write what a dict cannot hold -------------------------

@dataclasses.dataclass(frozen=True)
class Raw:
    """YAML text written verbatim (tags, .nan, dates)."""

    text: str


class DupMap(list):
    """A mapping as a list of (key, value) pairs, so a key can appear twice."""


def _scalar(value) -> str:
    if isinstance(value, Raw):
        return value.text
    if value is None or isinstance(value, bool):
        return {None: "null", True: "true", False: "false"}[value]
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return ".nan" if math.isnan(value) else (".inf" if value > 0 else "-.inf")
        text = repr(value)
        if "e" in text and "." not in text:  # YAML 1.1 floats need a dot
            mantissa, exponent = text.split("e")
            text = f"{mantissa}.0e{exponent}"
        return text
    return json.dumps(str(value))  # a JSON string is a double-quoted YAML string


def _pairs(node):
    return list(node) if isinstance(node, DupMap) else list(node.items())


def emit(node) -> str:
    """Flow-style YAML of ``node``."""
    if isinstance(node, (dict, DupMap)):
        return "{" + ", ".join(f"{emit(k)}: {emit(v)}" for k, v in _pairs(node)) + "}"
    if isinstance(node, list):
        return "[" + ", ".join(emit(v) for v in node) + "]"
    return _scalar(node)


def emit_document(node) -> str:
    """One top-level key per line (so line numbers mean something), flow style below."""
    if isinstance(node, (dict, DupMap)) and _pairs(node):
        return "".join(f"{emit(k)}: {emit(v)}\n" for k, v in _pairs(node))
    return emit(node) + "\n"


# --- the built-in files and their mutations ---------------------------------------------

def config_tree(obj):
    """A config dataclass as plain YAML data (init fields only)."""
    if dataclasses.is_dataclass(obj):
        return {f.name: config_tree(getattr(obj, f.name)) for f in dataclasses.fields(obj) if f.init}
    if isinstance(obj, tuple):
        return [config_tree(v) for v in obj]
    return obj


def _read(path: Path):
    return yaml.safe_load(path.read_text())


BASES = {
    "scenario": [(name, _read(SCENES_DIR / f"{name}.yaml")) for name in builtin_names()],
    "pipeline": [("reference_controller", _read(REPO / "experiments/configs/reference_controller.yaml")),
                 ("full", {"variant": "WIDTH_GRR", **config_tree(PipelineConfig())})],
    "tune": [("tune_controller", _read(DEFAULT_PARAMS))],
    "suites": [("suites", _read(SUITES_FILE))],
    "baseline": [("baseline", _read(BASELINE_FILE))],
}
SUITE_NAMES = set(BASES["suites"][0][1]["suites"])
REFERENCE_KEYS = {"target", "like", "scenario", "variant"}
NOT_FINITE = [Raw(".nan"), Raw(".inf"), Raw("-.inf"), Raw("1.0e+400"), Raw("9" * 400)]
NUMBERS_BAD = [1e308, 10 ** 30, -10 ** 30, Raw("0x7fffffffffffffffffff")]
WRONG_TYPES = ["oops", [1, "a"], {"bogus": 1}, True, None, 7, 3.5, Raw("2001-12-14"),
               Raw("!!set {a, b}"), Raw("!!binary aGVsbG8="), Raw("2001-13-45"), Raw("!!int abc"), ""]
TAGS = [f'!!python/object/apply:os.system ["touch {MARKER}"]',
        f'!!python/object/apply:subprocess.call [["touch", "{MARKER}"]]',
        f'!!python/object/new:os.system ["touch {MARKER}"]',
        "!!python/name:os.system ''", "!!python/module:os ''", "!mpf/custom {a: 1}",
        '!!python/object:pathlib.Path {}']
WHOLE_FILES = [b"", b"   \n", b"# only a comment\n", b"~\n", b"- a\n- b\n", b"42\n", b"just words\n",
               b"- " * 4200 + b"x\n", b"[" * 4000 + b"]" * 4000, b"- " * 4000 + b"x\n", b"a: [1, 2\n", b"a: {b: 1\n", b"\t- tab\n", b"a: b: c\n"]
"""Whole files; the first deep one is longer than C_LOADER_MAX_CHARS, so the Python parser
nests too deeply. In block style it gets there in 0.01 s; the flow-style "[" * 5000 takes
1 s a parse and is kept in test_inputs_that_once_crashed_hung_or_slipped_through."""


def paths(node, here=()):
    """Every (path, value) below ``node``, the root excluded."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for key, value in items:
        yield here + (key,), value
        yield from paths(value, here + (key,))


def parent_and_key(tree, path):
    node = tree
    for key in path[:-1]:
        node = node[key]
    return node, path[-1]


_LAYOUTS: dict[str, list[np.ndarray]] = {}


def obstacle_points(name: str) -> list[list[float]]:
    """A point inside each obstacle of a built-in scenario's arena (seed 0)."""
    if name not in _LAYOUTS:
        scenario = resolve_scenario(load_scenario(name)[0], 0)
        _LAYOUTS[name] = build_arena(mujoco.MjSpec(), scenario.arena).polygons()
    return [[round(float(x), 3) for x in np.mean(p, axis=0)] for p in _LAYOUTS[name]]


@st.composite
def mutations(draw, kind: str):
    """(label, file bytes, path of the mutated node or (), whether no file of this
    mutation can be valid) of one mutated file."""
    name, base = draw(st.sampled_from(BASES[kind]))
    tree = copy.deepcopy(base)
    ops = ["drop", "dup_key", "dup_item", "wrong_type", "number", "negative", "reference",
           "unknown_field", "tag", "bad_string", "utf8", "whole_file", "truncate"]
    if kind == "scenario":
        ops.append("wall")
    op = draw(st.sampled_from(ops))
    everything = list(paths(tree))
    where: tuple = ()
    never_valid = op in ("tag", "utf8", "wall")

    if op in ("drop", "wrong_type", "number", "negative", "tag", "bad_string", "reference", "dup_item",
              "dup_key", "unknown_field"):
        if op == "number" or op == "negative":
            chosen = [(p, v) for p, v in everything if isinstance(v, (int, float)) and not isinstance(v, bool)]
        elif op == "bad_string":
            chosen = [(p, v) for p, v in everything if isinstance(v, str)]
        elif op == "reference":
            chosen = [(p, v) for p, v in everything if p[-1] in REFERENCE_KEYS] or \
                [(p, v) for p, v in everything if isinstance(v, dict)]
        elif op == "dup_item":
            chosen = [(p, v) for p, v in everything if isinstance(v, list) and v]
        elif op in ("dup_key", "unknown_field"):
            chosen = [(p, v) for p, v in everything if isinstance(v, dict) and v] + [((), tree)]
        else:
            chosen = everything
        if not chosen:  # e.g. no list to duplicate an item of
            op, chosen = "drop", everything
        path, value = draw(st.sampled_from(chosen))
        where = path
        if op == "drop":
            parent, key = parent_and_key(tree, path)
            del parent[key]
        elif op == "dup_item":
            value.insert(draw(st.integers(0, len(value))), copy.deepcopy(draw(st.sampled_from(value))))
        elif op == "dup_key":
            key = draw(st.sampled_from(list(value)))
            again = draw(st.sampled_from([copy.deepcopy(value[key]), "other", 0]))
            pairs = DupMap(list(value.items()) + [(key, again)])
            if path:
                parent, last = parent_and_key(tree, path)
                parent[last] = pairs
            else:
                tree = pairs
            where = path or (key,)
            never_valid = True
        elif op == "unknown_field":
            value[draw(st.sampled_from(["bogus", "Duration", "speed", "nobody"]))] = 1
        elif op == "reference" and isinstance(value, dict):
            key = draw(st.sampled_from(list(value))) if value else None
            if key is not None:
                value["nobody." + str(key) if "." in str(key) else "nobody"] = value.pop(key)
        else:
            new = {"wrong_type": lambda: draw(st.sampled_from(WRONG_TYPES)),
                   "number": lambda: draw(st.sampled_from(NUMBERS_BAD + NOT_FINITE)),
                   "negative": lambda: draw(st.sampled_from([-1, -0.001, -abs(value) - 1.0])),
                   "tag": lambda: Raw(draw(st.sampled_from(TAGS))),
                   "bad_string": lambda: draw(st.sampled_from(["zzz_not_an_option", " ", "nobody", "\u00e9\u00e8"])),
                   "reference": lambda: draw(st.sampled_from(["nobody", "NO_SUCH_VARIANT", "no_such_scene"])),
                   }[op]()
            parent, key = parent_and_key(tree, path)
            parent[key] = new
            never_valid = never_valid or new in NOT_FINITE
    elif op == "wall":
        points = obstacle_points(name)
        person = draw(st.integers(0, len(tree["people"]) - 1))
        steps = [i for i, s in enumerate(tree["people"][person].get("path", [])) if "to" in s]
        point = draw(st.sampled_from(points))
        where = ("people", person)
        if steps and draw(st.booleans()):
            tree["people"][person]["path"][draw(st.sampled_from(steps))]["to"] = point
        elif draw(st.booleans()):
            tree["people"][person]["start"].update(x=point[0], y=point[1])
        else:
            tree.setdefault("robot", {})["start"] = {"x": point[0], "y": point[1], "yaw": 0.0}
            where = ("robot",)
    data = emit_document(tree).encode("utf-8")
    if op == "utf8":
        at = draw(st.integers(0, len(data)))
        data = data[:at] + draw(st.sampled_from([b"\xff", b"\xc3", b"\xe9t\xe9", b"\xed\xa0\x80"])) + data[at:]
    elif op == "whole_file":
        data = draw(st.sampled_from(WHOLE_FILES))
    elif op == "truncate":
        data = data[:draw(st.integers(0, len(data)))]
    return f"{kind}/{name}/{op}", data, where, never_valid


# --- judging one file -----------------------------------------------------------------

def accepted_by_loaders(kind: str, path: Path, suite: str) -> bool:
    """True if the loaders accept the file; False on a ConfigError; anything else raises."""
    try:
        if kind == "scenario":
            scenario, source = load_scenario(str(path))
            World(resolve_scenario(scenario, 0), source, 0)  # geometry checks and compile, no render
        elif kind == "pipeline":
            load_pipeline_config("WIDTH_GRR", path)
        elif kind == "tune":
            load_space(path)
        elif kind == "suites":
            load_suite(suite, path)
        else:
            load_baseline(path)
    except ConfigError:
        return False
    return True


def cli_args(kind: str, path: Path, out: Path, suite: str) -> list[str]:
    return {
        "scenario": ["run", str(path), "--out", str(out), "--quiet", "--seconds", "0.1"],
        "pipeline": ["run", "default", "--config", str(path), "--out", str(out), "--quiet"],
        "tune": ["tune", "--study", "fuzz", "--scenarios", "default", "--trials", "1",
                 "--params", str(path), "--storage", str(out)],
        "suites": ["regress", "--suite", suite, "--suites-file", str(path), "--out", str(out), "--quiet"],
        "baseline": ["regress", "--suite", "smoke", "--baseline", str(path), "--out", str(out), "--quiet"],
    }[kind]


@contextlib.contextmanager
def time_limit(seconds: float):
    def expire(*_):
        raise TimeoutError(f"no answer within {seconds} s (a hang)")
    previous = signal.signal(signal.SIGALRM, expire)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def check_rejection(argv: list[str], path: Path, out: Path) -> str:
    """Run the CLI in this process on a file the loaders reject; returns the error line."""
    err, std = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(std):
        code = main(argv)
    lines = err.getvalue().strip().splitlines()
    assert code == 2, (code, err.getvalue())
    assert len(lines) == 1, err.getvalue()
    line = lines[0]
    prefix = f"mpf {argv[0]}: error: {path}: "
    assert line.startswith(prefix), line
    assert WHERE.match(line[len(prefix):]), f"names no field or line: {line}"
    assert "Traceback" not in line
    assert not out.exists(), f"{out} left behind by: {line}"
    return line


def fuzz_kind(kind: str, examples: int, workdir: Path, stats: Counter, valid_runs: list) -> None:
    cases = iter(range(10 ** 9))

    @settings(max_examples=examples, derandomize=True, database=None, deadline=None,
              suppress_health_check=list(HealthCheck))
    @given(case=mutations(kind))
    def check(case):
        label, data, where, never_valid = case
        number = next(cases)
        path = workdir / f"{kind}_{number}.yaml"
        out = workdir / f"out_{kind}_{number}"
        path.write_bytes(data)
        suite = where[1] if kind == "suites" and len(where) > 1 and where[1] in SUITE_NAMES else "smoke"
        with time_limit(EXAMPLE_TIMEOUT_S):
            valid = accepted_by_loaders(kind, path, suite)
            if valid:
                assert not never_valid, f"{label}: the loaders accept {data[:300]!r}"
                stats[f"{kind} valid"] += 1
                if kind == "scenario" and len(valid_runs) < 2:
                    valid_runs.append((cli_args(kind, path, out, suite), out))
                return
            check_rejection(cli_args(kind, path, out, suite), path, out)
        stats[f"{kind} rejected"] += 1
        stats[label.split("/")[-1]] += 1
        assert not (Path.cwd() / MARKER).exists(), f"a YAML tag ran code: {label}"

    check()


EXAMPLES = {"scenario": 120, "pipeline": 70, "tune": 45, "suites": 40, "baseline": 40}


def test_generated_bad_files_are_rejected_with_one_line(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    stats: Counter = Counter()
    valid_runs: list = []
    for kind, examples in EXAMPLES.items():
        fuzz_kind(kind, examples, tmp_path, stats, valid_runs)
    rejected = sum(v for k, v in stats.items() if k.endswith(" rejected"))
    print(dict(stats))
    assert rejected >= 200, dict(stats)
    for kind in EXAMPLES:
        assert stats[f"{kind} rejected"] >= 20, dict(stats)
    for op in ("drop", "dup_key", "wrong_type", "number", "negative", "reference", "tag", "utf8",
               "whole_file", "wall"):
        assert stats[op] >= 1, (op, dict(stats))
    for argv, out in valid_runs:  # a mutation the loaders accept also runs
        with contextlib.redirect_stdout(io.StringIO()):
            assert main(argv) == 0
        assert (out / "metrics.json").exists()
    assert not (tmp_path / MARKER).exists()


def test_built_in_files_round_trip_through_the_writer(tmp_path):
    for kind, bases in BASES.items():
        for name, tree in bases:
            assert yaml.safe_load(emit_document(tree)) == tree, (kind, name)
    path = tmp_path / "full.yaml"
    path.write_text(emit_document(BASES["pipeline"][1][1]))
    assert load_pipeline_config("WIDTH_GRR", path) == load_pipeline_config("WIDTH_GRR")


@pytest.mark.parametrize("kind, data", [
    ("scenario", b"follow: {target: alice}\nfollow: {target: bob}\npeople: []\n"),
    ("pipeline", b"controller: !!python/object/apply:os.system ['touch " + MARKER.encode() + b"']\n"),
    ("tune", b"parameters: {controller.max_v: {low: .nan, high: 1.0}}\n"),
    ("suites", b"suites: {smoke: {episodes: [{scenario: default, variant: WIDTH_GRR, seeds: [-1]}]}}\n"),
])
def test_bad_files_in_a_fresh_process_give_exit_2_and_no_traceback(tmp_path, kind, data):
    path, out = tmp_path / "bad.yaml", tmp_path / "out"
    path.write_bytes(data)
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    proc = subprocess.run([sys.executable, "-m", "mpf", *cli_args(kind, path, out, "smoke")], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0], proc.stderr
    assert not out.exists() and not (tmp_path / MARKER).exists()


DEFAULT_TEXT = (SCENES_DIR / "default.yaml").read_text()
BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{n}: &{n} [{', '.join([f'*{p}'] * 9)}]\n" for p, n in zip("abcdefgh", "bcdefghi"))


@pytest.mark.parametrize("text, message", [
    (DEFAULT_TEXT.replace("duration: 36.0", "duration: 36.0\nduration: 5"), "invalid YAML at line 6: duplicate key 'duration'"),
    (DEFAULT_TEXT.replace("duration: 36.0", "duration: " + "9" * 400), "duration: 99999"),
    (DEFAULT_TEXT.replace("duration: 36.0", "duration: 2001-13-45"), "cannot read timestamp '2001-13-45'"),
    (DEFAULT_TEXT.replace("duration: 36.0", "duration: !!int abc"), "cannot read int 'abc'"),
    ("duration: " + "[" * 5000 + "]" * 5000 + "\n", "invalid YAML: nested too deeply"),
    (DEFAULT_TEXT.replace("y: 0.0, yaw: 0.0}\n    path", "y: 1.0e+30, yaw: 0.0}\n    path"),
     "people[0].start.y: 1e+30 is out of range; numbers must lie within +-1e+09"),
    (BOMB + DEFAULT_TEXT, "a: unknown field"),
])
def test_inputs_that_once_crashed_hung_or_slipped_through(tmp_path, text, message):
    """Found by the generator: tracebacks (deep nesting, a 400-digit number, bad dates),
    a silently accepted duplicate key, a person 1e30 m away, and an exponential repr of an
    aliased structure (a 'billion laughs' file took seconds per level)."""
    path, out = tmp_path / "bad.yaml", tmp_path / "out"
    path.write_text(text)
    with time_limit(5):
        line = check_rejection(["run", str(path), "--out", str(out), "--quiet"], path, out)
    assert message in line, line
