"""Fast memory (history) sums for step-by-step FODE solvers (Book §2.2.2).

A fractional time stepper needs, at every step n, lag sums

    S_n = sum_{j=0}^{n-1} k_{n-j} s_j

of a stored signal s (right-hand-side values f_j, or solution values y_j for
the L1 scheme) against a fixed kernel k (quadrature weights). Computed
naively this is O(N^2). Here the triangle {(n, j): j < n} is split into
squares in the manner of Hairer, Lubich and Schlichte (1985) and of
Garrappa's FDE codes: the grid is cut into leaves of ``_BLOCK`` steps; at
every leaf boundary m the contribution of the last L = _BLOCK * lowbit(m /
_BLOCK) samples to the next L steps (the *far field*) is added in one go, by
a dense Toeplitz product for L <= ``_DENSE`` and beyond by one FFT product
of size 2L whose kernel spectrum is computed once per L (the same kernel
segment serves every boundary of that level; the leading lags are summed
directly, as in :func:`focontrol.special.causal_convolve`); only the lags
inside the current leaf (the *near field*, fewer than ``_BLOCK`` terms) are
left to the stepper. Every pair (n, j) is counted exactly once; the total
cost is O(N log^2 N) for N steps, and the per-step work is a dot product of
at most ``_BLOCK`` terms.

The signal is stored as ``signal[n, c]`` (time-major) over ``n_cols``
columns: the components of the system, or, for an ensemble of k members,
component i of member j in column ``i * k + j``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.fft as sfft

from .._typing import FloatArray, IntArray

__all__: list[str] = []

#: Steps per leaf: lags inside a leaf are summed by the stepper.
_BLOCK = 16
#: Far-field squares up to this side are dense Toeplitz products, longer ones FFT.
_DENSE = 256
#: In the FFT squares the lags up to this one are summed directly.
_HEAD = 32


class _Memory:
    """Far-field history sums of one stored signal against one or several kernels.

    Parameters
    ----------
    groups : list of (IntArray, FloatArray)
        For each group of columns sharing the same kernels: the column
        indices and the kernels, shape (n_kernels, n_steps + 1); only
        ``k_1 .. k_N`` are used.
    n_cols : int
        Number of columns of the signal.
    n_steps : int
        Index N of the last step; samples s_0 .. s_N.

    Notes
    -----
    ``far[n, r, c]`` holds the part of S_n (kernel r, column c) from the
    samples before the leaf of n; it is final once the leaf of n begins.
    The stepper writes ``signal[n]`` and calls :meth:`close_leaf` at every
    leaf end; :meth:`sums` and :meth:`push` wrap both for array steppers.
    """

    def __init__(
        self, groups: list[tuple[IntArray, FloatArray]], n_cols: int, n_steps: int
    ) -> None:
        self.n_ker = groups[0][1].shape[0]
        self.size = n_steps + 1
        self.n_cols = n_cols
        whole = len(groups) == 1 and groups[0][0].shape[0] == n_cols
        self._groups: list[tuple[Any, FloatArray]] = [
            (slice(None) if whole else idx, ker) for idx, ker in groups
        ]
        self.signal: FloatArray = np.zeros((self.size, n_cols))
        self.far: FloatArray = np.zeros((self.size, self.n_ker, n_cols))
        # far as rows (n, r) of the stacked squares (a view): one += per dense square
        self._far_rows: FloatArray = self.far.reshape(self.size * self.n_ker, n_cols)
        self._dense: dict[tuple[int, int], FloatArray] = {}
        self._fft: dict[tuple[int, int], FloatArray] = {}
        self._heads: dict[int, FloatArray] = {}
        # per-column kernels k_1..k_B, reversed: rev[r, i, c] = k_{B-i} of column c
        rev = np.zeros((self.n_ker, _BLOCK, n_cols))
        for idx, ker in groups:
            m = min(ker.shape[1] - 1, _BLOCK)
            padded = np.zeros((self.n_ker, _BLOCK))
            padded[:, :m] = ker[:, 1 : m + 1]
            rev[:, :, idx] = padded[:, ::-1, None]
        self.rev: FloatArray = rev

    def near_lists(self) -> list[list[list[list[float]]]]:
        """Python lists ``out[c][r][d] = [k_d, ..., k_1]`` of column c, kernel r, d <= B."""
        out = []
        for c in range(self.n_cols):
            per_ker = []
            for r in range(self.n_ker):
                ks = self.rev[r, ::-1, c].tolist()  # k_1 .. k_B
                per_ker.append([ks[:d][::-1] for d in range(_BLOCK + 1)])
            out.append(per_ker)
        return out

    def _toeplitz(self, g: int, length: int) -> FloatArray:
        """Stacked dense squares T[i * n_ker + r, j] = k^(r)_{L + i - j} of group g."""
        key = (g, length)
        mat = self._dense.get(key)
        if mat is None:
            ker = self._groups[g][1]
            lags = length + np.arange(length)[:, None] - np.arange(length)[None, :]
            padded = np.zeros((self.n_ker, 2 * length))
            m = min(ker.shape[1], 2 * length)
            padded[:, :m] = ker[:, :m]
            mat = np.ascontiguousarray(
                np.moveaxis(padded[:, lags], 0, 1).reshape(length * self.n_ker, length)
            )
            self._dense[key] = mat
        return mat

    def _spectra(self, g: int, length: int) -> FloatArray:
        """rfft (size 2L) of k_{x+1}, x = 0..2L-2, with the head lags 1.._HEAD zeroed."""
        key = (g, length)
        spec = self._fft.get(key)
        if spec is None:
            ker = self._groups[g][1]
            seg = np.zeros((self.n_ker, 2 * length))
            m = min(ker.shape[1] - 1, 2 * length - 1)
            seg[:, :m] = ker[:, 1 : m + 1]
            seg[:, :_HEAD] = 0.0
            spec = sfft.rfft(seg, axis=1)
            self._fft[key] = spec
        return spec

    def _head(self, g: int) -> FloatArray:
        """Stacked head triangle H[i * n_ker + r, j] = k^(r)_{_HEAD + i - j} (j >= i)."""
        mat = self._heads.get(g)
        if mat is None:
            ker = self._groups[g][1]
            lags = _HEAD + np.arange(_HEAD)[:, None] - np.arange(_HEAD)[None, :]
            padded = np.zeros((self.n_ker, 2 * _HEAD))
            m = min(ker.shape[1], 2 * _HEAD)
            padded[:, :m] = ker[:, :m]
            tri = np.where(lags <= _HEAD, padded[:, lags], 0.0)
            mat = np.ascontiguousarray(np.moveaxis(tri, 0, 1).reshape(_HEAD * self.n_ker, _HEAD))
            self._heads[g] = mat
        return mat

    def _square(self, g: int, length: int, block: FloatArray, n_tgt: int) -> FloatArray:
        """Far field of ``block`` (L samples) on the next n_tgt steps, shape (n_tgt, n_ker, cols).

        Lags up to ``_HEAD`` (the large leading weights, which meet only the
        first ``_HEAD`` targets) are summed directly; the others by one FFT
        product of size 2L with the cached kernel spectrum (no wrap-around
        reaches the targets): accuracy about eps * ||k_tail||_2 * ||block||_2,
        as in :func:`focontrol.special.causal_convolve`.
        """
        if length <= _DENSE:
            prod = (self._toeplitz(g, length) @ block).reshape(length, self.n_ker, -1)
            return prod[:n_tgt]
        size = 2 * length
        spec = self._spectra(g, length)  # (n_ker, L + 1)
        # transforms along the last (contiguous) axis: 2-3x faster than along
        # axis 0 for several columns
        sig = sfft.rfft(block.T, n=size, axis=-1)  # (cols, L + 1)
        circ = sfft.irfft(spec[:, None, :] * sig[None], n=size, axis=-1)  # (n_ker, cols, 2L)
        out: FloatArray = circ[:, :, length - 1 : length - 1 + n_tgt].transpose(2, 0, 1).copy()
        head = (self._head(g) @ block[length - _HEAD :]).reshape(_HEAD, self.n_ker, -1)
        h = min(_HEAD, n_tgt)
        out[:h] += head[:h]
        return out

    def close_leaf(self, m: int) -> None:
        """Add the far field of the samples before m (a leaf boundary) to later steps."""
        if m % _BLOCK != 0 or m >= self.size:
            return
        q = m // _BLOCK
        length = _BLOCK * (q & -q)
        n_tgt = min(length, self.size - m)
        src = self.signal[m - length : m]
        if length <= _DENSE and isinstance(self._groups[0][0], slice):
            # the frequent small squares (every leaf end) of one kernel group: the
            # rows of the targets only; 2-3 columns one by one (BLAS's matrix
            # product is 2x slower there than two matrix-vector products)
            rows = self._toeplitz(0, length)[: n_tgt * self.n_ker]
            tgt = self._far_rows[m * self.n_ker : (m + n_tgt) * self.n_ker]
            if 1 < self.n_cols <= 3 and length >= 128:
                for c in range(self.n_cols):
                    tgt[:, c] += rows.dot(src[:, c])
            else:
                tgt += rows.dot(src)
            return
        for g, (idx, _ker) in enumerate(self._groups):
            if isinstance(idx, slice):
                self.far[m : m + n_tgt] += self._square(g, length, src, n_tgt)
            else:
                self.far[m : m + n_tgt, :, idx] += self._square(g, length, src[:, idx], n_tgt)

    def sums(self, n: int) -> FloatArray:
        """Return S_n for every kernel, shape (n_kernels, n_cols)."""
        a = (n // _BLOCK) * _BLOCK
        out: FloatArray = self.far[n].copy()
        d = n - a
        if d:
            out += np.einsum("rec,ec->rc", self.rev[:, _BLOCK - d :], self.signal[a:n])
        return out

    def push(self, n: int, value: Any) -> None:
        """Store s_n and, at a leaf end, add the far field."""
        self.signal[n] = value
        self.close_leaf(n + 1)


def _direct_sums(kernel: FloatArray, signal: FloatArray) -> FloatArray:
    """Reference O(N^2) lag sums S_n = sum_{j<n} k_{n-j} s_j (tests only)."""
    n = signal.shape[-1]
    out = np.zeros_like(signal)
    for i in range(1, n):
        out[..., i] = signal[..., :i] @ kernel[i:0:-1]
    return out
