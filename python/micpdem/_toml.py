"""A Python dict -> TOML text, for micpdem.load_scenario(dict) (the C++ loader then validates it).

Tables become [a] / [a.b] sections, lists of dicts [[a]] arrays of tables, other lists inline
arrays; numpy scalars and arrays are accepted. Floats are written with repr(), which round-trips.
"""
from __future__ import annotations

import json
import math
import re

_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


class ConversionError(ValueError):
    """A value that has no TOML form (raised as micpdem.ScenarioError by load_scenario)."""


def _key(k) -> str:
    if not isinstance(k, str):
        raise ConversionError(f"key {k!r}: keys must be strings")
    return k if _BARE.match(k) else json.dumps(k, ensure_ascii=False)


def _plain(v):
    """numpy scalars/arrays -> Python values; tuples -> lists."""
    try:
        import numpy as np
    except ImportError:  # pragma: no cover - numpy is a dependency
        np = None
    if np is not None:
        if isinstance(v, np.ndarray):
            return v.tolist()
        if isinstance(v, np.generic):
            return v.item()
    if isinstance(v, tuple):
        return list(v)
    return v


def _is_table(v) -> bool:
    return isinstance(v, dict)


def _is_table_array(v) -> bool:
    v = _plain(v)
    return isinstance(v, list) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def _value(v, where: str) -> str:
    v = _plain(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x, f"{where}[{i}]") for i, x in enumerate(v)) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x, f'{where}.{k}')}" for k, x in v.items()) + "}"
    raise ConversionError(
        f"key '{where}' = {v!r}: has no TOML form (use a number, string, bool, list or dict)")


def _emit(table: dict, prefix: str, out: list[str]) -> None:
    # Plain keys first (they belong to the current header), then sub-tables and arrays of tables.
    for k, v in table.items():
        if not (_is_table(v) or _is_table_array(v)):
            out.append(f"{_key(k)} = {_value(v, prefix + '.' + k if prefix else k)}")
    for k, v in table.items():
        path = f"{prefix}.{_key(k)}" if prefix else _key(k)
        if _is_table(v):
            out.append("")
            out.append(f"[{path}]")
            _emit(v, path, out)
        elif _is_table_array(v):
            for element in _plain(v):
                out.append("")
                out.append(f"[[{path}]]")
                _emit(element, path, out)


def to_toml(table: dict) -> str:
    """The TOML text of a (nested) dict."""
    if not isinstance(table, dict):
        raise ConversionError("a scenario must be a dict of tables")
    out: list[str] = []
    _emit(table, "", out)
    return "\n".join(out).lstrip("\n") + "\n"
