"""Columns from the extension as numpy arrays: numbers arrive as ``(dtype, bytes)``, words
and columns with gaps as lists."""

from __future__ import annotations

from typing import Any, Dict

import numpy as np


def decode(value: Any) -> np.ndarray:
    """One column as a numpy array (a writable copy; lists become object arrays)."""
    if isinstance(value, tuple):
        dtype, data = value
        return np.frombuffer(data, dtype=np.dtype(dtype)).copy()
    return np.array(value, dtype=object)


def decode_all(columns: Dict[str, Any]) -> Dict[str, np.ndarray]:
    """Every column of a dict, in order."""
    return {k: decode(v) for k, v in columns.items()}
