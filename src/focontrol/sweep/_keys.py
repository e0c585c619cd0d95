"""Stable point keys and per-point seeds.

The key of a point is a hash of its parameters alone (names and values, in
any order), the same in every process, on every machine and in every Python
session (no ``hash()``, which is salted per process). Numbers are compared
by value: 1 and 1.0 give the same key. The point's seed is drawn from
``numpy.random.SeedSequence(seed, spawn_key=(key,))``, so it depends only on
the sweep seed and the key.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["point_key", "point_seed"]

_INT_EXACT = 2**53


def _canon(v: Any) -> str:
    if isinstance(v, bool):
        return f"b:{v}"
    if isinstance(v, int):
        return f"f:{float(v)!r}" if abs(v) < _INT_EXACT else f"i:{v}"
    if isinstance(v, float):
        return f"f:{v!r}"
    return f"s:{v}"


def point_key(params: Mapping[str, Any]) -> str:
    """16 hex digits of the SHA-256 of the canonical parameter text."""
    text = json.dumps(sorted((str(k), _canon(v)) for k, v in params.items()))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def point_seed(seed: int, key: str) -> int:
    """Seed in [0, 2^63) of the point ``key`` in a sweep seeded with ``seed``."""
    ss = np.random.SeedSequence(seed, spawn_key=(int(key, 16),))
    return int(ss.generate_state(1, np.uint64)[0]) >> 1
