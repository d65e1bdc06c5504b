"""A result object whose attributes are the keys of the CLI's JSON output."""

from __future__ import annotations

from typing import Any

import numpy as np


def _value(v: Any) -> Any:
    """Lists of numbers become numpy arrays; dicts become results; the rest stays."""
    if isinstance(v, dict):
        return Result(v)
    if isinstance(v, list):
        if v and all(isinstance(x, bool) for x in v):
            return np.array(v, dtype=bool)
        if v and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v):
            return np.array(v, dtype=np.float64)
        return [_value(x) for x in v]
    return v


class Result:
    """Attributes named as the JSON keys of the matching CLI command (``.keys()`` lists them)."""

    _data: dict[str, Any]

    def __init__(self, data: dict[str, Any]) -> None:
        self._data = data
        for k, v in data.items():
            setattr(self, k, _value(v))

    def __getattr__(self, name: str) -> Any:
        # Only reached for a name that is not a key: the attributes are the JSON keys.
        if name.startswith("_"):
            raise AttributeError(name)
        raise AttributeError(f"{type(self).__name__} has no key {name!r}; its keys: {', '.join(self.keys())}")

    def keys(self) -> list[str]:
        """The attribute names, in the CLI's JSON order."""
        return list(self._data)

    def to_dict(self) -> dict[str, Any]:
        """The plain data, as the CLI's ``--json`` prints it."""
        return dict(self._data)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({', '.join(self.keys())})"
