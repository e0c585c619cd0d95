"""Point functions of the sweep tests (importable by worker processes and subprocesses)."""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np


def noisy(a: float, b: int, seed: int) -> dict[str, Any]:
    """Deterministic outputs that depend on the point and its seed."""
    rng = np.random.default_rng(seed)
    return {"s": a * b, "noise": float(rng.standard_normal()), "big": a > 1.0, "tag": f"b{b}"}


def slow(a: float, b: int, seed: int, pause: float = 0.05) -> dict[str, Any]:
    """As noisy, after a pause (a point that takes time)."""
    time.sleep(pause)
    return noisy(a, b, seed)


def flaky(x: float) -> dict[str, float]:
    """Raises for x < 0 (a failing point), returns sqrt otherwise."""
    if x < 0:
        raise ValueError(f"x must be >= 0, got {x}")
    return {"root": math.sqrt(x)}


class Interrupt:
    """Point function that raises KeyboardInterrupt at its n-th call."""

    def __init__(self, n: int) -> None:
        self.n = n
        self.calls = 0

    def __call__(self, a: float, b: int, seed: int) -> dict[str, Any]:
        self.calls += 1
        if self.calls == self.n:
            raise KeyboardInterrupt
        return noisy(a, b, seed)
