"""Discrete Oustaloup filters: pole-zero matching and prewarped Tustin (Book §12.1.2, §12.2.2).

The continuous Oustaloup filter of s^gamma (Book eqs. (12.2)–(12.3), product
over k = 1..N as corrected in docs/errata.md E12.1) has real zeros
-w'_k and poles -w_k,

    w'_k = wb wu^((2k-1-gamma)/N),  w_k = wb wu^((2k-1+gamma)/N),
    wu = sqrt(wh/wb),  K = wh^gamma.

"oustaloup-matched" maps them by z = exp(s T) (``c2d(...,'matched')``) and
sets the gain so that |H(exp(j w0 T))| = w0^gamma at the geometric mean
w0 = sqrt(wb wh). "oustaloup-tustin" is the book's indirect route of
Example 4: the same filter discretized by Tustin, optionally prewarped
(``c2d(H, T, 'prewarp', wc)``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..._errors import AccuracyWarning
from ..._validation import check_int, check_real
from ..discrete_filter import DiscreteFilter
from ..oustaloup import _oustaloup_zpk
from ._base import DiscretizationMethod

__all__ = [
    "OustaloupMatched",
    "OustaloupTustin",
]


@dataclass(frozen=True)
class _OustaloupBase(DiscretizationMethod):
    N: int = 8
    wb: float | None = None
    wh: float | None = None

    options: ClassVar[tuple[str, ...]] = ("N", "wb", "wh")
    _decades: ClassVar[float] = 4.0
    _wh_frac: ClassVar[float] = 0.5

    def __post_init__(self) -> None:
        check_int("N", self.N, ge=1)
        if self.wb is not None:
            check_real("wb", self.wb, gt=0.0)
        if self.wh is not None:
            check_real("wh", self.wh, gt=0.0)
        if self.wb is not None and self.wh is not None and not self.wb < self.wh:
            raise ValueError(f"wb must be < wh, got wb={self.wb:g}, wh={self.wh:g}")

    def edges(self, dt: float) -> tuple[float, float]:
        """Band (wb, wh) with the defaults resolved for this dt."""
        wh = self.wh if self.wh is not None else self._wh_frac * math.pi / dt
        wb = self.wb if self.wb is not None else wh * 10.0 ** (-self._decades)
        if not wb < wh:
            raise ValueError(f"wb must be < wh, got wb={wb:g}, wh={wh:g}")
        return wb, wh


@dataclass(frozen=True)
class OustaloupMatched(_OustaloupBase):
    """Oustaloup filter mapped by pole-zero matching z = exp(sT).

    Parameters
    ----------
    N : int, default 8
        Number of zero/pole pairs, N >= 1.
    wb, wh : float, optional
        Band in rad/s, wb < wh <= pi/T; defaults wh = pi/(2T) and
        wb = wh * 1e-4.

    Notes
    -----
    Stable and minimum phase by construction (all poles and zeros in
    (0, 1)); gain matched at sqrt(wb wh). Within 1 dB / 5 deg of
    (j w)^alpha on [12 wb, wh/16] when N >= 1.25 decades(wb, wh). Cost O(N).
    """

    name: ClassVar[str] = "oustaloup-matched"

    def validate(self, dt: float) -> None:
        _, wh = self.edges(dt)
        if wh > math.pi / dt * (1.0 + 1e-12):
            raise ValueError(
                f"wh must be <= the Nyquist frequency pi/dt = {math.pi / dt:g} rad/s, got {wh:g}"
            )

    def _discretize(self, alpha: float, dt: float) -> DiscreteFilter:
        wb, wh = self.edges(dt)
        zc, pc, _ = _oustaloup_zpk(alpha, wb, wh, self.N)
        zd = np.exp(zc * dt)
        pd = np.exp(pc * dt)
        w0 = math.sqrt(wb * wh)
        e = complex(math.cos(w0 * dt), math.sin(w0 * dt))
        mag = abs(np.prod(e - zd) / np.prod(e - pd))
        k = w0**alpha / mag
        return DiscreteFilter.from_zpk(zd, pd, k, dt, method=self.name)

    def band(self, alpha: float, dt: float) -> tuple[float, float] | None:
        wb, wh = self.edges(dt)
        if 1.25 * math.log10(wh / wb) > self.N:
            return None
        return (wb * 12.0, min(wh / 16.0, 0.1 * math.pi / dt))


@dataclass(frozen=True)
class OustaloupTustin(_OustaloupBase):
    """Oustaloup filter discretized by (prewarped) Tustin: Book Example 4.

    Parameters
    ----------
    N : int, default 8
        Number of zero/pole pairs, N >= 1.
    wb, wh : float, optional
        Band in rad/s, wb < wh; defaults wh = pi/(2T), wb = wh * 1e-4.
        wh above the Nyquist frequency is allowed (Book Example 4) but warns.
    prewarp : float, optional
        Prewarping frequency in rad/s, 0 < prewarp < pi/T.

    Notes
    -----
    Tustin maps the stable continuous filter to a stable discrete one;
    the band above Nyquist is folded into [0, pi/T] (warping).
    """

    prewarp: float | None = None

    name: ClassVar[str] = "oustaloup-tustin"
    options: ClassVar[tuple[str, ...]] = ("N", "wb", "wh", "prewarp")

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.prewarp is not None:
            check_real("prewarp", self.prewarp, gt=0.0)

    def validate(self, dt: float) -> None:
        _, wh = self.edges(dt)
        if self.prewarp is not None and not self.prewarp < math.pi / dt:
            raise ValueError(
                f"prewarp must be < the Nyquist frequency pi/dt = {math.pi / dt:g} rad/s, "
                f"got {self.prewarp:g}"
            )
        if wh > math.pi / dt:
            warnings.warn(
                f"wh = {wh:g} rad/s is above the Nyquist frequency {math.pi / dt:g} rad/s; "
                "the discrete filter cannot follow the band edge (Book Example 4)",
                AccuracyWarning,
                stacklevel=4,
            )

    def _generating(self, dt: float) -> tuple[list[float], list[float]]:
        k = 2.0 / dt if self.prewarp is None else self.prewarp / math.tan(self.prewarp * dt / 2.0)
        return [k, -k], [1.0, 1.0]

    def _discretize(self, alpha: float, dt: float) -> DiscreteFilter:
        import scipy.signal as ssig
        wb, wh = self.edges(dt)
        zc, pc, kc = _oustaloup_zpk(alpha, wb, wh, self.N)
        if self.prewarp is None:
            fs = 1.0 / dt
        else:
            fs = self.prewarp / (2.0 * math.tan(self.prewarp * dt / 2.0))
        zd, pd, kd = ssig.bilinear_zpk(zc, pc, kc, fs)
        return DiscreteFilter.from_zpk(np.real(zd), np.real(pd), float(kd), dt, method=self.name)

    def band(self, alpha: float, dt: float) -> tuple[float, float] | None:
        wb, wh = self.edges(dt)
        if 1.25 * math.log10(wh / wb) > self.N:
            return None
        return (wb * 12.0, min(wh / 16.0, 0.1 * math.pi / dt))
