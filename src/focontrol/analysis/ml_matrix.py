"""Matrix Mittag-Leffler function E_{alpha,beta}(A t^alpha) (Book §3.2).

The free response of the commensurate state space D^alpha x = A x with the
Caputo initial state x0 is x(t) = E_alpha(A t^alpha) x0 (Book eqs.
(3.42)-(3.47)); the book computes the matrix function by inverse Laplace
transforms, by the Jordan (eigen-) decomposition (3.51)-(3.52) or by
Cayley-Hamilton (3.53)-(3.57), all three assuming distinct eigenvalues
(Book §3.2). Here:

* ``||A|| t^alpha <= 1``: the matrix power series sum (A t^alpha)^k /
  Gamma(alpha k + beta) (no cancellation there);
* otherwise, if A has a well-conditioned eigenbasis (cond(V) <= 1e5): V
  diag(E(lambda_i t^alpha)) V^{-1};
* otherwise (defective or nearly defective A): the blocked Schur-Parlett
  algorithm of Davies and Higham with the Taylor series of E on each block of
  clustered eigenvalues, whose derivatives come from
  :func:`focontrol.special.mittag_leffler_deriv` -- the approach of Garrappa
  and Popolizio. All times share one Schur form and one factorization of
  each Sylvester operator, so N times cost O(N n^3) vector operations, not N
  Python loops.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.special as sps

from .._errors import NumericalError
from .._typing import ArrayLike
from .._validation import as_float_array, check_real

__all__ = ["mittag_leffler_matrix"]

#: Largest eigenvector condition number for the diagonalization route.
_COND_MAX = 1e5
#: Relative radius of an eigenvalue cluster in the Schur-Parlett route.
_CLUSTER = 1e-3
#: Samples per chunk (bounds the memory to about 2**22 complex entries).
_CHUNK_ENTRIES = 2**22


def _matrix(A: Any) -> np.ndarray[Any, Any]:
    arr = np.asarray(A)
    if arr.dtype == object or arr.dtype.kind not in "biufc":
        raise TypeError(f"A must be a numeric matrix, got dtype {arr.dtype}")
    if arr.ndim == 0:
        arr = arr.reshape(1, 1)
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1] or arr.shape[0] == 0:
        raise ValueError(f"A must be a non-empty square matrix, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("A must contain only finite values")
    return np.asarray(arr, dtype=complex if arr.dtype.kind == "c" else float)


def mittag_leffler_matrix(
    A: ArrayLike,
    alpha: float,
    beta: float = 1.0,
    *,
    t: ArrayLike | None = None,
    vector: ArrayLike | None = None,
) -> np.ndarray[Any, Any]:
    """Matrix Mittag-Leffler function E_{alpha,beta}(A t^alpha).

    Parameters
    ----------
    A : array_like, shape (n, n)
        Real or complex square matrix.
    alpha : float
        First parameter, alpha > 0.
    beta : float, default 1.0
        Second parameter, beta > 0.
    t : array_like of float, shape (N,), optional
        Times t >= 0; None evaluates E_{alpha,beta}(A) itself.
    vector : array_like, shape (n,), optional
        If given, return E(A t^alpha) @ vector instead of the matrices.

    Returns
    -------
    numpy.ndarray
        Shape (n, n) (t None), (N, n, n), or (n,) / (N, n) with ``vector``;
        real for real A and vector, complex otherwise.

    Raises
    ------
    TypeError
        If ``A`` is not numeric.
    ValueError
        If ``A`` is not square and finite, ``alpha`` or ``beta`` is not
        > 0, ``t`` is negative, or ``vector`` has the wrong length.
    NumericalError
        If the Taylor series of a diagonal block does not converge or the
        result is not finite.

    Notes
    -----
    Route per time: power series for ||A||_1 t^alpha <= 1; eigendecomposition
    when cond(V) <= 1e5 (error about cond(V) eps |E|); blocked Schur-Parlett
    otherwise (clusters of relative radius 1e-3, reordered with LAPACK
    ``ztrexc``; Taylor series sum_k E^{(k)}(sigma t^alpha) (t^alpha N)^k / k! on
    each block, which terminates for an exactly defective block; block
    Parlett recurrence for the rest, T_II X - X T_JJ = ... being independent
    of t). Cost O(N n^3) plus N n Mittag-Leffler evaluations per route.

    References
    ----------
    Book §3.2, eqs. (3.42)-(3.47), (3.51)-(3.57)
    (all three book methods need distinct eigenvalues). P. I. Davies, N. J.
    Higham, "A Schur-Parlett algorithm for computing matrix functions", SIAM
    J. Matrix Anal. Appl. 25 (2003) 464-485; R. Garrappa, M. Popolizio,
    "Computing the matrix Mittag-Leffler function with applications to
    fractional calculus", J. Sci. Comput. 77 (2018) 129-153.

    Examples
    --------
    >>> import numpy as np
    >>> E = mittag_leffler_matrix([[-1.0]], 0.5, t=[1.0])
    >>> round(float(E[0, 0, 0]), 5)  # E_0.5(-1)
    0.42758
    """
    a = _matrix(A)
    al = check_real("alpha", alpha, gt=0.0)
    be = check_real("beta", beta, gt=0.0)
    n = a.shape[0]
    scalar_t = t is None
    tt = np.ones(1) if t is None else as_float_array("t", t, ndim=None).reshape(-1)
    if np.any(tt < 0):
        raise ValueError(f"t must be >= 0, got {float(np.min(tt)):g}")
    v = None
    if vector is not None:
        v = np.asarray(vector)
        if v.dtype.kind not in "biufc" or v.shape not in ((n,), (n, 1)):
            raise ValueError(f"vector must have shape ({n},), got {np.shape(vector)}")
        v = v.reshape(n)
        if not np.all(np.isfinite(v)):
            raise ValueError("vector must contain only finite values")
    real = a.dtype.kind == "f" and (v is None or v.dtype.kind in "biuf")
    sc = np.power(tt, al) if t is not None else np.ones(1)
    out = np.zeros((tt.size, n) if v is not None else (tt.size, n, n), dtype=complex)
    norm = float(np.linalg.norm(a, 1))
    small = sc * norm <= 1.0
    if np.any(small):
        out[small] = _series(a, al, be, sc[small], v)
    rest = np.flatnonzero(~small)
    if rest.size:
        w, vec = np.linalg.eig(a)
        cond = float(np.linalg.cond(vec)) if np.all(np.isfinite(vec)) else math.inf
        step = max(1, _CHUNK_ENTRIES // (n * n))
        if cond <= _COND_MAX:
            vinv = np.linalg.inv(vec)
            for s0 in range(0, rest.size, step):
                idx = rest[s0 : s0 + step]
                out[idx] = _eig_route(w, vec, vinv, al, be, sc[idx], v)
        else:
            sch = _SchurParlett(a, al, be)
            for s0 in range(0, rest.size, step):
                idx = rest[s0 : s0 + step]
                f = sch(sc[idx])
                out[idx] = f @ v if v is not None else f
    if not np.all(np.isfinite(out)):
        raise NumericalError("the matrix Mittag-Leffler function is not finite")
    res = out.real.copy() if real else out
    return res[0] if scalar_t else res


def _series(
    a: np.ndarray[Any, Any], al: float, be: float, sc: np.ndarray[Any, Any], v: Any
) -> np.ndarray[Any, Any]:
    """sum_k (a s)^k / Gamma(al k + be) for s with ||a s|| <= 1."""
    n = a.shape[0]
    norm = float(np.linalg.norm(a, 1))
    b = a / norm if norm > 0 else a
    x = sc * norm  # <= 1
    p = np.eye(n, dtype=complex) if v is None else np.asarray(v, dtype=complex).copy()
    res = np.zeros((sc.size, *p.shape), dtype=complex)
    xk = np.ones_like(x)
    for k in range(2000):
        g = float(sps.rgamma(al * k + be))
        res += (g * xk)[(...,) + (None,) * p.ndim] * p
        if k > 2 and g * float(np.max(xk, initial=0.0)) < 1e-18:
            break
        p = b @ p
        xk = xk * x
    return res


def _eig_route(
    w: Any, vec: Any, vinv: Any, al: float, be: float, sc: Any, v: Any
) -> np.ndarray[Any, Any]:
    from ..special.mittag_leffler import mittag_leffler

    z = np.multiply.outer(sc, w)  # (N, n)
    e = np.asarray(mittag_leffler(z.astype(complex), al, be), dtype=complex)
    if v is not None:
        c = vinv @ v  # (n,)
        return np.asarray((e * c) @ vec.T)
    return np.asarray(np.einsum("ij,kj,jl->kil", vec, e, vinv))


def _single_linkage(z: np.ndarray[Any, Any], radius: np.ndarray[Any, Any]) -> list[list[int]]:
    """Single-linkage groups of indices: i ~ j when |z_i - z_j| <= radius[i], i < j.

    Groups are listed in the order of their first index, each sorted. Union-find
    with path halving, O(n^2) pair tests (n is a matrix order or a degree).
    """
    n = z.size
    parent = list(range(n))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i in range(n):
        for j in range(i + 1, n):
            if abs(z[i] - z[j]) <= radius[i]:
                parent[find(i)] = find(j)
    groups: dict[int, list[int]] = {}
    for i in range(n):
        groups.setdefault(find(i), []).append(i)
    return list(groups.values())


class _SchurParlett:
    """Blocked Schur-Parlett evaluation of E_{al,be}(s T) for many s."""

    def __init__(self, a: np.ndarray[Any, Any], al: float, be: float) -> None:
        from scipy.linalg import lapack

        t, q = sla.schur(a.astype(complex), output="complex")
        d = np.diag(t).copy()
        n = d.size
        scale = max(1.0, float(np.max(np.abs(d))))
        labels = [0] * n
        for k, grp in enumerate(_single_linkage(d, np.full(n, _CLUSTER * scale))):
            for i in grp:
                labels[i] = k
        target = sorted(labels)
        # move eigenvalues so that each cluster is contiguous
        for pos in range(n):
            if labels[pos] == target[pos]:
                continue
            j = next(k for k in range(pos + 1, n) if labels[k] == target[pos])
            t, q, info = lapack.ztrexc(t, q, j + 1, pos + 1, wantq=1)
            if info != 0:  # pragma: no cover - LAPACK reordering failure
                raise NumericalError(f"Schur reordering failed (ztrexc info={info})")
            labels.insert(pos, labels.pop(j))
        self.t = t
        self.q = q
        self.al, self.be = al, be
        bounds = [0]
        for k in range(1, n):
            if labels[k] != labels[k - 1]:
                bounds.append(k)
        bounds.append(n)
        self.blocks = [(bounds[i], bounds[i + 1]) for i in range(len(bounds) - 1)]
        # factorized Sylvester operators L(X) = T_II X - X T_JJ
        self.lu: dict[tuple[int, int], Any] = {}
        for bi, (i0, i1) in enumerate(self.blocks):
            for bj in range(bi + 1, len(self.blocks)):
                j0, j1 = self.blocks[bj]
                tii, tjj = t[i0:i1, i0:i1], t[j0:j1, j0:j1]
                mi, mj = i1 - i0, j1 - j0
                kron = np.kron(np.eye(mj), tii) - np.kron(tjj.T, np.eye(mi))
                self.lu[(bi, bj)] = sla.lu_factor(kron)

    def _diag_block(self, i0: int, i1: int, sc: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
        from ..special.mittag_leffler import mittag_leffler_deriv

        tb = self.t[i0:i1, i0:i1]
        m = i1 - i0
        sigma = complex(np.trace(tb) / m)
        nil = tb - sigma * np.eye(m)
        z = sc * sigma
        out = np.zeros((sc.size, m, m), dtype=complex)
        pk = np.eye(m, dtype=complex)
        sk = np.ones_like(sc)
        conv = False
        for k in range(m + 40):
            dk = np.asarray(mittag_leffler_deriv(z, self.al, self.be, k), dtype=complex)
            term = (dk * sk / math.factorial(k))[:, None, None] * pk
            out += term
            if k >= m - 1:
                tn = float(np.max(np.abs(term), initial=0.0))
                if tn <= 1e-16 * max(1.0, float(np.max(np.abs(out)))):
                    conv = True
                    break
            pk = pk @ nil
            sk = sk * sc
            if not np.any(pk):
                conv = True
                break
        if not conv:
            raise NumericalError(
                "the Taylor series of the Mittag-Leffler function on a cluster of eigenvalues "
                "did not converge; A is too far from normal for this t"
            )
        return out

    def __call__(self, sc: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
        t = self.t
        nb = len(self.blocks)
        ns = sc.size
        n = t.shape[0]
        f = np.zeros((ns, n, n), dtype=complex)
        for i0, i1 in self.blocks:
            f[:, i0:i1, i0:i1] = self._diag_block(i0, i1, sc)
        for dist in range(1, nb):
            for bi in range(nb - dist):
                bj = bi + dist
                i0, i1 = self.blocks[bi]
                j0, j1 = self.blocks[bj]
                tij = t[i0:i1, j0:j1]
                rhs = f[:, i0:i1, i0:i1] @ tij - tij @ f[:, j0:j1, j0:j1]
                for bk in range(bi + 1, bj):
                    k0, k1 = self.blocks[bk]
                    rhs += f[:, i0:i1, k0:k1] @ t[k0:k1, j0:j1]
                    rhs -= t[i0:i1, k0:k1] @ f[:, k0:k1, j0:j1]
                mi, mj = i1 - i0, j1 - j0
                vec = rhs.transpose(0, 2, 1).reshape(ns, mi * mj).T  # column-major vec
                sol = sla.lu_solve(self.lu[(bi, bj)], vec)
                f[:, i0:i1, j0:j1] = sol.T.reshape(ns, mj, mi).transpose(0, 2, 1)
        return np.asarray(self.q @ f @ self.q.conj().T)
