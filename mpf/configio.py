"""Typed, validated loading of YAML mappings into frozen dataclasses.

A config class is a frozen dataclass whose fields carry type hints and optional
metadata: ``doc`` (one line for the README), ``unit``, and ``range=(lo, hi)``
(inclusive; ``None`` for an open end). Supported field types: bool, int, float, str,
``Literal[...]``, ``tuple[T, ...]`` and fixed tuples, ``X | None``, nested config
dataclasses, ``Uniform`` (a random draw declared as ``{uniform: [lo, hi]}``) and unions
of those (a union of dataclasses is resolved by which fields the mapping has).

Errors are ``ConfigError`` with one line naming the source, the field path, the value
and what is allowed. YAML is read with ``yaml.safe_load``: nothing is ever constructed
from tags or evaluated.
"""
from __future__ import annotations

import dataclasses
import math
import reprlib
import types
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, Mapping, TypeVar, Union

import numpy as np
import yaml

T = TypeVar("T")
INT_LIMIT = 2 ** 63
"""Integer config values must lie in [-INT_LIMIT, INT_LIMIT) (64-bit)."""
FLOAT_LIMIT = 1e9
"""Float config values must lie in [-FLOAT_LIMIT, FLOAT_LIMIT]: no quantity of the
testbed (m, s, px, gains, weights) is larger, and a huge one only overflows later."""


class ConfigError(ValueError):
    """A config or scenario file is malformed; the message is one line."""

    def __init__(self, source: str, path: str, message: str):
        self.source, self.path = source, path
        where = f"{source}: {path}: " if path else f"{source}: "
        super().__init__(where + message)


class MissingExtra(ImportError):
    """An optional dependency is not installed; the message names the extra that brings it."""

    def __init__(self, what: str, extra: str, missing: str):
        super().__init__(f"{what} needs the [{extra}] extra ({missing} is not installed): "
                         f"pip install 'mpf-testbed[{extra}]'")


@dataclass(frozen=True)
class Uniform:
    """A scalar drawn uniformly from [lo, hi] when a scenario is resolved with a seed."""

    uniform: tuple[float, float]

    def __post_init__(self):
        lo, hi = self.uniform
        if not lo <= hi:
            raise ValueError(f"range [{lo}, {hi}] is inverted; need lo <= hi")


class _Strict:
    """Mixin of a safe YAML loader that also refuses duplicate keys (PyYAML keeps the
    last one silently) and reports a scalar it cannot construct (e.g. the date
    2001-13-45) as a YAML error at the scalar's line, instead of a bare ValueError."""

    def construct_mapping(self, node, deep=False):
        if isinstance(node, yaml.MappingNode):
            seen = set()
            for key_node, _ in node.value:
                if key_node.tag == "tag:yaml.org,2002:merge":
                    continue
                key = self.construct_object(key_node, deep=True)
                if isinstance(key, typing.Hashable) and key in seen:
                    raise yaml.constructor.ConstructorError(
                        None, None, f"duplicate key {_short(key)}", key_node.start_mark)
                if isinstance(key, typing.Hashable):
                    seen.add(key)
        return super().construct_mapping(node, deep)

    def construct_object(self, node, deep=False):
        try:
            return super().construct_object(node, deep)
        except (ValueError, TypeError, AttributeError, OverflowError) as exc:
            tag = node.tag.rsplit(":", 1)[-1]
            value = f" {_short(node.value)}" if isinstance(node, yaml.ScalarNode) else ""
            raise yaml.constructor.ConstructorError(
                None, None, f"cannot read {tag}{value} ({exc})", node.start_mark) from None


class _StrictLoader(_Strict, yaml.SafeLoader):
    """Pure-Python strict loader: nesting too deep ends in a RecursionError."""


class _StrictCLoader(_Strict, getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """The same on libyaml's parser (about 10x faster) where PyYAML has it."""


C_LOADER_MAX_CHARS = 8192
"""libyaml's parser recurses in C and crashes the process beyond about 20 000 levels of
nesting; a text this short cannot nest that deep, longer ones use the Python parser."""


def read_yaml(path: str | Path) -> Any:
    """Parse a YAML file safely; raises ConfigError naming the file on any failure.

    Only plain data is built (no tags that construct objects); duplicate keys and
    nesting deeper than Python's recursion limit are errors too.
    """
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except FileNotFoundError:
        raise ConfigError(str(path), "", "file not found") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(str(path), "", f"not valid UTF-8 (byte {exc.start})") from None
    except OSError as exc:
        raise ConfigError(str(path), "", f"cannot read: {exc.strerror}") from None
    try:
        return yaml.load(text, Loader=_StrictCLoader if len(text) <= C_LOADER_MAX_CHARS else _StrictLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f" at line {mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or type(exc).__name__
        raise ConfigError(str(path), "", f"invalid YAML{line}: {' '.join(str(problem).split())}") from None
    except RecursionError:
        raise ConfigError(str(path), "", "invalid YAML: nested too deeply") from None


def load(cls: type[T], data: Any, source: str, path: str = "", base: T | None = None) -> T:
    """Build config dataclass ``cls`` from parsed YAML ``data`` (None means all defaults).

    With ``base`` (an instance of ``cls``), fields the mapping leaves out keep the base's
    values, recursively, instead of the class defaults.
    """
    if data is None:
        data = {}
    if base is not None:
        return _convert_dataclass(cls, data, source, path, base)
    return _convert(cls, data, source, path)


def _describe(tp: Any) -> str:
    origin = typing.get_origin(tp)
    if origin is Literal:
        return "one of " + ", ".join(repr(a) for a in typing.get_args(tp))
    if origin in (Union, types.UnionType):
        return " or ".join(_describe(a) for a in typing.get_args(tp))
    if origin is tuple:
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return f"a list of {_describe(args[0])}"
        return f"a list of {len(args)} ({', '.join(_describe(a) for a in args)})"
    if tp is type(None):
        return "null"
    if dataclasses.is_dataclass(tp):
        if tp is Uniform:
            return "{uniform: [lo, hi]}"
        return "a mapping with fields " + ", ".join(f.name for f in dataclasses.fields(tp))
    return {float: "a number", int: "an integer", bool: "true or false",
            str: "a string"}.get(tp, getattr(tp, "__name__", str(tp)))


_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxtuple, _REPR.maxdict, _REPR.maxset = 3, 6, 6, 4, 4
_REPR.maxstring = _REPR.maxother = _REPR.maxlong = 50


def _short(value: Any) -> str:
    """A bounded repr (an aliased YAML structure can be exponentially large)."""
    text = _REPR.repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _join(path: str, name: str | int) -> str:
    if isinstance(name, int):
        return f"{path}[{name}]"
    return f"{path}.{name}" if path else name


def _convert(tp: Any, value: Any, source: str, path: str) -> Any:
    origin = typing.get_origin(tp)

    def bad() -> ConfigError:
        return ConfigError(source, path, f"{_short(value)} is not allowed; expected {_describe(tp)}")

    if tp is Any:
        return value
    if origin in (Union, types.UnionType):
        return _convert_union(tp, value, source, path)
    if origin is Literal:
        if value in typing.get_args(tp) and type(value) in {type(a) for a in typing.get_args(tp)}:
            return value
        raise bad()
    if origin is tuple:
        if not isinstance(value, (list, tuple)):
            raise bad()
        args = typing.get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], v, source, _join(path, i)) for i, v in enumerate(value))
        if len(value) != len(args):
            raise bad()
        return tuple(_convert(a, v, source, _join(path, i)) for i, (a, v) in enumerate(zip(args, value)))
    if dataclasses.is_dataclass(tp):
        return _convert_dataclass(tp, value, source, path)
    if tp is bool:
        if isinstance(value, bool):
            return value
        raise bad()
    if tp is int:
        if isinstance(value, int) and not isinstance(value, bool):
            if not -INT_LIMIT <= value < INT_LIMIT:
                raise ConfigError(source, path, f"{_short(value)} is out of range; integers must fit in 64 bits")
            return value
        raise bad()
    if tp is float:
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            try:
                number = float(value)
            except OverflowError:  # an integer beyond the float range
                number = math.inf
            if not math.isfinite(number):
                raise ConfigError(source, path, f"{_short(value)} is not allowed; expected a finite number")
            if abs(number) > FLOAT_LIMIT:
                raise ConfigError(source, path, f"{_short(value)} is out of range; numbers must lie "
                                  f"within +-{FLOAT_LIMIT:g}")
            return number
        raise bad()
    if tp is str:
        if isinstance(value, str):
            return value
        raise bad()
    raise TypeError(f"unsupported config type {tp!r} at {path}")


def _convert_union(tp: Any, value: Any, source: str, path: str) -> Any:
    args = typing.get_args(tp)
    if value is None and type(None) in args:
        return None
    options = [a for a in args if a is not type(None)]
    structs = [a for a in options if dataclasses.is_dataclass(a)]
    if isinstance(value, Mapping) and structs:
        keys = {str(k) for k in value}
        fitting = [s for s in structs if _fits(s, keys)]
        if len(fitting) == 1:
            return _convert_dataclass(fitting[0], value, source, path)
        forms = "; ".join("{" + ", ".join(f.name for f in dataclasses.fields(s)) + "}" for s in structs)
        raise ConfigError(source, path, f"mapping with keys {sorted(keys)} matches "
                          f"{'no' if not fitting else 'more than one'} allowed form: {forms}")
    specific = None  # the error of an option of the value's own kind, e.g. a number out of range
    for option in options:
        if dataclasses.is_dataclass(option):
            continue
        try:
            return _convert(option, value, source, path)
        except ConfigError as exc:
            if specific is None and _same_kind(option, value):
                specific = exc
    raise specific or ConfigError(source, path, f"{_short(value)} is not allowed; expected {_describe(tp)}")


def _same_kind(tp: Any, value: Any) -> bool:
    """Whether ``value`` has the Python type that scalar or tuple type ``tp`` takes."""
    if typing.get_origin(tp) is tuple:
        return isinstance(value, (list, tuple))
    if tp in (int, float):
        return isinstance(value, (int, float) if tp is float else int) and not isinstance(value, bool)
    return tp in (bool, str) and isinstance(value, tp)


def _fits(cls: type, keys: set[str]) -> bool:
    fields = {f.name: f for f in dataclasses.fields(cls)}
    required = {n for n, f in fields.items() if _is_required(f)}
    return keys <= set(fields) and required <= keys


def _is_required(f: dataclasses.Field) -> bool:
    return f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING


def _convert_dataclass(cls: type, value: Any, source: str, path: str, base: Any = None) -> Any:
    if not isinstance(value, Mapping):
        raise ConfigError(source, path, f"{_short(value)} is not allowed; expected {_describe(cls)}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    for key in value:
        if key not in fields:
            raise ConfigError(source, _join(path, str(key)),
                              f"unknown field; allowed: {', '.join(fields)}")
    kwargs = {}
    for name, f in fields.items():
        where = _join(path, name)
        if name not in value:
            if base is not None:
                kwargs[name] = getattr(base, name)
            elif _is_required(f):
                raise ConfigError(source, where, "missing required field")
            continue
        inner = getattr(base, name) if base is not None else None
        if dataclasses.is_dataclass(inner) and isinstance(value[name], Mapping):
            converted = _convert_dataclass(type(inner), value[name], source, where, inner)
        else:
            converted = _convert(hints[name], value[name], source, where)
        _check_range(f, converted, source, where)
        kwargs[name] = converted
    try:
        return cls(**kwargs)
    except ValueError as exc:
        raise ConfigError(source, path or cls.__name__, str(exc)) from None


def _check_range(f: dataclasses.Field, value: Any, source: str, where: str) -> None:
    bounds = f.metadata.get("range")
    if bounds is None or value is None:
        return
    lo, hi = bounds
    numbers = value.uniform if isinstance(value, Uniform) else (
        value if isinstance(value, tuple) else (value,))
    for number in numbers:
        if not isinstance(number, (int, float)):
            continue
        if (lo is not None and number < lo) or (hi is not None and number > hi):
            allowed = f"[{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}]"
            raise ConfigError(source, where, f"{_short(value)} is out of range; allowed {allowed}")


def resolve(obj: T, rng: np.random.Generator) -> T:
    """Replace every ``Uniform`` inside config ``obj`` by a draw from ``rng``.

    Fields are visited in declaration order, so one seed gives one result.
    """
    if isinstance(obj, Uniform):
        lo, hi = obj.uniform
        return float(rng.uniform(lo, hi))
    if isinstance(obj, tuple):
        return tuple(resolve(v, rng) for v in obj)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        changes = {f.name: resolve(getattr(obj, f.name), rng)
                   for f in dataclasses.fields(obj) if f.init}
        return dataclasses.replace(obj, **changes)
    return obj


def _struct_members(tp: Any) -> list[type]:
    """Config dataclasses a field type holds: itself, tuple items, union members."""
    origin = typing.get_origin(tp)
    if dataclasses.is_dataclass(tp) and tp is not Uniform:
        return [tp]
    if origin is tuple:
        return [m for a in typing.get_args(tp) if a is not Ellipsis for m in _struct_members(a)]
    if origin in (Union, types.UnionType):
        return [m for a in typing.get_args(tp) for m in _struct_members(a)]
    return []


def _allowed(f: dataclasses.Field) -> str:
    bounds = f.metadata.get("range")
    if bounds is None:
        return ""
    lo, hi = bounds
    return f"[{'-inf' if lo is None else f'{lo:.4g}'}, {'inf' if hi is None else f'{hi:.4g}'}]"


def field_docs(cls: type, prefix: str = "") -> list[tuple[str, str, str, str]]:
    """Rows (field path, type and range, default, doc with unit) describing ``cls``.

    Lists of structures appear as ``name[]``; each form of a union of structures is
    listed under the same path.
    """
    rows = []
    hints = typing.get_type_hints(cls)
    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        name = _join(prefix, f.name)
        tp = hints[f.name]
        members = _struct_members(tp)
        if f.default is not dataclasses.MISSING:
            default = "" if members else repr(f.default)
        elif f.default_factory is not dataclasses.MISSING:
            default = ""
        else:
            default = "required"
        unit = f.metadata.get("unit")
        doc = f.metadata.get("doc", "") + (f" [{unit}]" if unit else "")
        kind = "mapping" if dataclasses.is_dataclass(tp) and tp is not Uniform else _describe(tp)
        if members and not dataclasses.is_dataclass(tp):
            kind = "list" if typing.get_origin(tp) is tuple else kind
        allowed = _allowed(f)
        rows.append((name, kind + (f", {allowed}" if allowed else ""), default, doc))
        inner = name + "[]" if typing.get_origin(tp) is tuple else name
        for member in members:
            rows.extend(field_docs(member, inner))
    return rows
