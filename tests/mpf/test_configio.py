from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import pytest

from mpf.configio import ConfigError, Uniform, load, read_yaml, resolve


@dataclass(frozen=True)
class Inner:
    x: float = field(default=1.0, metadata=dict(range=(0.0, None)))
    kind: Literal["a", "b"] = "a"
    speed: float | Uniform = 1.0


@dataclass(frozen=True)
class Walk:
    to: tuple[float, float]
    speed: float = 1.0


@dataclass(frozen=True)
class Wait:
    wait: float


@dataclass(frozen=True)
class Outer:
    inner: Inner = field(default_factory=Inner)
    path: tuple[Walk | Wait, ...] = ()
    name: str | None = None


def test_valid_mapping_builds_nested_dataclasses():
    cfg = load(Outer, {"inner": {"x": 3, "speed": {"uniform": [1, 2]}},
                       "path": [{"to": [1, 2]}, {"wait": 3}]}, "f.yaml")
    assert cfg.inner.x == 3.0 and isinstance(cfg.inner.x, float)
    assert cfg.path == (Walk((1.0, 2.0)), Wait(3.0))
    assert cfg.inner.speed == Uniform((1.0, 2.0))


def test_resolve_draws_uniform_reproducibly():
    cfg = load(Outer, {"inner": {"speed": {"uniform": [1, 2]}}}, "f.yaml")
    a = resolve(cfg, np.random.default_rng(3))
    b = resolve(cfg, np.random.default_rng(3))
    c = resolve(cfg, np.random.default_rng(4))
    assert a == b and a != c
    assert 1.0 <= a.inner.speed <= 2.0


@pytest.mark.parametrize("data, message", [
    ({"inner": {"x": -1}}, "f.yaml: inner.x: -1.0 is out of range"),
    ({"inner": {"kind": "c"}}, "f.yaml: inner.kind: 'c' is not allowed; expected one of 'a', 'b'"),
    ({"zz": 1}, "f.yaml: zz: unknown field; allowed: inner, path, name"),
    ({"path": [{"to": [1]}]}, "f.yaml: path[0].to: [1] is not allowed"),
    ({"path": [{"foo": 1}]}, "f.yaml: path[0]: mapping with keys ['foo'] matches no allowed form"),
    ({"inner": {"speed": {"uniform": [3, 1]}}}, "f.yaml: inner.speed: range [3.0, 1.0] is inverted"),
    ({"inner": {"x": float("nan")}}, "f.yaml: inner.x: nan is not allowed; expected a finite number"),
    ({"inner": {"x": True}}, "f.yaml: inner.x: True is not allowed; expected a number"),
    ({"inner": 5}, "f.yaml: inner: 5 is not allowed; expected a mapping"),
    ({"path": [{"to": [1, 2], "wait": 1}]}, "f.yaml: path[0]: mapping with keys"),
    ([1, 2], "f.yaml: [1, 2] is not allowed; expected a mapping"),
])
def test_bad_values_give_one_line_errors(data, message):
    with pytest.raises(ConfigError) as err:
        load(Outer, data, "f.yaml")
    assert str(err.value).startswith(message)
    assert "\n" not in str(err.value)


def test_read_yaml_refuses_object_tags_and_bad_bytes(tmp_path):
    evil = tmp_path / "evil.yaml"
    evil.write_text("x: !!python/object/apply:os.system ['echo pwned']\n")
    with pytest.raises(ConfigError, match="evil.yaml: invalid YAML"):
        read_yaml(evil)
    binary = tmp_path / "bin.yaml"
    binary.write_bytes(b"x: \xff\xfe\n")
    with pytest.raises(ConfigError, match="bin.yaml: not valid UTF-8"):
        read_yaml(binary)
    with pytest.raises(ConfigError, match="missing.yaml: file not found"):
        read_yaml(tmp_path / "missing.yaml")


def test_load_over_a_base_keeps_the_bases_values_for_missing_fields():
    base = Outer(inner=Inner(x=5.0, kind="b"), name="base")
    cfg = load(Outer, {"inner": {"x": 7}}, "f.yaml", base=base)
    assert cfg == Outer(inner=Inner(x=7.0, kind="b"), name="base")
    with pytest.raises(ConfigError, match="inner.zz: unknown field"):
        load(Outer, {"inner": {"zz": 1}}, "f.yaml", base=base)
