"""Commensurate-order state space, realizations and Kalman tests (Book Ch. 3).

:class:`FOSS` is D^alpha x = A x + B u, y = C x + D u (Book §3.1, eqs.
(3.1)-(3.3), Caputo derivative, so ``x0`` is the physical initial state),
with transfer matrix G(s) = C (s^alpha I - A)^{-1} B + D (eq. (3.7)).
:func:`realize` builds the controllable, observable and modal (diagonal or
Jordan) canonical forms of a SISO FOTF (Book §3.1.2, eqs. (3.12)-(3.26),
docs/errata.md E1.12); :func:`ctrb`, :func:`obsv` and the rank
tests implement Book §3.3-3.4 (eqs. (3.80), (3.100)): controllability and
observability of a commensurate FO system are Kalman's rank conditions on
(A, B) and (A, C).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from .._typing import ArrayLike, ComplexArray, FloatArray
from .._validation import as_complex_array, check_option, check_real
from .commensurate import commensurate_base, lambda_polynomial, principal_sheet_roots
from .fpoly import ORDER_TOL, FPoly

if TYPE_CHECKING:
    from .fotf import FOTF

__all__ = ["FOSS", "ctrb", "is_controllable", "is_observable", "obsv", "realize"]

_EPS = float(np.finfo(float).eps)


def _matrix(name: str, x: Any) -> np.ndarray[Any, Any]:
    try:
        arr = np.asarray(x)
    except ValueError as exc:
        raise ValueError(f"{name} must be a 2-D array ({exc})") from None
    if arr.dtype == object or arr.dtype.kind not in "biufc":
        raise TypeError(f"{name} must be numeric, got array of dtype {arr.dtype}")
    if arr.ndim > 2:
        raise ValueError(f"{name} must be at most 2-D, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must contain only finite values")
    dtype = complex if arr.dtype.kind == "c" else float
    return np.asarray(arr, dtype=dtype)


class FOSS:
    """Commensurate-order state space D^alpha x = A x + B u, y = C x + D u.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix (real or complex, finite).
    B : array_like, shape (n, m)
        Input matrix; a 1-D array of length n is a column.
    C : array_like, shape (p, n)
        Output matrix; a 1-D array of length n is a row.
    D : array_like, shape (p, m)
        Feedthrough; a scalar is broadcast to (p, m).
    alpha : float
        Commensurate order, > 0 (Book §3.1 assumes 0 < alpha <= 1).
    x0 : array_like, shape (n,), optional
        Caputo initial state (default zeros).

    Returns
    -------
    FOSS
        The model (immutable).

    Raises
    ------
    ValueError
        If a shape does not match (the message gives both shapes), a value
        is not finite, or alpha <= 0.
    TypeError
        If a matrix is not numeric.

    Notes
    -----
    MIMO is allowed. ``poles()`` maps eig(A) to s = lambda**(1/alpha) on the
    principal sheet (eq. (3.9)); ``is_stable()`` is Matignon's condition
    |arg eig(A)| > alpha pi/2 (eq. (3.10)). Cost O(n^3).

    References
    ----------
    Book §3.1, eqs. (3.1)-(3.10).

    Examples
    --------
    >>> sys = FOSS([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5)
    >>> sys.to_fotf()
    1/(s^0.5 + 1)
    """

    __slots__ = ("_A", "_B", "_C", "_D", "_alpha", "_x0")

    _A: np.ndarray[Any, Any]
    _B: np.ndarray[Any, Any]
    _C: np.ndarray[Any, Any]
    _D: np.ndarray[Any, Any]
    _alpha: float
    _x0: np.ndarray[Any, Any]

    def __init__(
        self,
        A: ArrayLike,
        B: ArrayLike,
        C: ArrayLike,
        D: ArrayLike,
        alpha: float,
        x0: ArrayLike | None = None,
    ) -> None:
        a = _matrix("A", A)
        if a.ndim < 2:
            a = a.reshape(1, 1) if a.size == 1 else a
        if a.ndim != 2 or a.shape[0] != a.shape[1]:
            raise ValueError(f"A must be square (n, n), got shape {a.shape}")
        n = a.shape[0]
        b = _matrix("B", B)
        if b.ndim < 2:
            b = b.reshape(n, -1) if b.size == n else b.reshape(1, -1)
        if b.shape[0] != n:
            raise ValueError(f"B must have {n} rows to match A of shape {a.shape}, got {b.shape}")
        c = _matrix("C", C)
        if c.ndim < 2:
            c = c.reshape(1, -1)
        if c.shape[1] != n:
            raise ValueError(
                f"C must have {n} columns to match A of shape {a.shape}, got {c.shape}"
            )
        m, p = b.shape[1], c.shape[0]
        d = _matrix("D", D)
        if d.ndim == 0 or (d.size == 1 and (p, m) != (1, 1) and d.ndim < 2):
            d = np.full((p, m), d.reshape(()).item(), dtype=d.dtype)
        elif d.ndim < 2:
            d = d.reshape(p, m) if d.size == p * m else d.reshape(1, -1)
        if d.shape != (p, m):
            raise ValueError(
                f"D must have shape ({p}, {m}) to match B {b.shape} and C {c.shape}, got {d.shape}"
            )
        al = check_real("alpha", alpha, gt=0.0)
        if x0 is None:
            x = np.zeros(n)
        else:
            x = np.asarray(_matrix("x0", x0)).reshape(-1)
            if x.size != n:
                raise ValueError(f"x0 must have shape ({n},) to match A {a.shape}, got {x.shape}")
        for arr in (a, b, c, d, x):
            arr.setflags(write=False)
        for k, v in zip(self.__slots__, (a, b, c, d, al, x), strict=True):
            object.__setattr__(self, k, v)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("FOSS is immutable")

    # ------------------------------------------------------------------ access
    @property
    def A(self) -> np.ndarray[Any, Any]:
        """State matrix (read-only)."""
        return self._A

    @property
    def B(self) -> np.ndarray[Any, Any]:
        """Input matrix (read-only)."""
        return self._B

    @property
    def C(self) -> np.ndarray[Any, Any]:
        """Output matrix (read-only)."""
        return self._C

    @property
    def D(self) -> np.ndarray[Any, Any]:
        """Feedthrough matrix (read-only)."""
        return self._D

    @property
    def alpha(self) -> float:
        """Commensurate order."""
        return float(self._alpha)

    @property
    def x0(self) -> np.ndarray[Any, Any]:
        """Caputo initial state (read-only)."""
        return self._x0

    @property
    def nstates(self) -> int:
        """Number of states n."""
        return int(self._A.shape[0])

    @property
    def ninputs(self) -> int:
        """Number of inputs m."""
        return int(self._B.shape[1])

    @property
    def noutputs(self) -> int:
        """Number of outputs p."""
        return int(self._C.shape[0])

    def issiso(self) -> bool:
        """Return True for one input and one output."""
        return self.ninputs == 1 and self.noutputs == 1

    def __repr__(self) -> str:
        def f(x: Any) -> str:
            return repr(np.asarray(x).tolist())

        return (
            f"FOSS(A={f(self._A)}, B={f(self._B)}, C={f(self._C)}, D={f(self._D)}, "
            f"alpha={self.alpha!r}" + (f", x0={f(self._x0)})" if np.any(self._x0) else ")")
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, FOSS):
            return NotImplemented
        return self.alpha == other.alpha and all(
            np.array_equal(getattr(self, k), getattr(other, k)) for k in ("A", "B", "C", "D", "x0")
        )

    def __hash__(self) -> int:
        return hash((self.alpha, self._A.tobytes(), self._B.tobytes(), self._C.tobytes()))

    # -------------------------------------------------------------- analysis
    def poles(self) -> ComplexArray:
        """Poles on the principal Riemann sheet.

        Returns
        -------
        numpy.ndarray of complex
            s = lambda**(1/alpha) for every eigenvalue lambda of A and every
            admissible branch (at most n for alpha <= 1).

        Notes
        -----
        Book eq. (3.9) with the principal branch; an eigenvalue with
        |arg lambda| >= alpha pi gives no principal-sheet pole. Cost O(n^3).

        References
        ----------
        Book §3.1.1, eq. (3.9).
        """
        lam = np.linalg.eigvals(self._A)
        integer = abs(self.alpha - round(self.alpha)) <= ORDER_TOL
        out = principal_sheet_roots(lam, self.alpha, integer=integer)
        return np.asarray(out[np.lexsort((out.imag, out.real))], dtype=complex)

    def is_stable(self, tol: float = 1e-10) -> bool:
        """Matignon's test: |arg eig(A)| > alpha pi/2 for every eigenvalue.

        Parameters
        ----------
        tol : float, default 1e-10
            Angle margin (rad) below which an eigenvalue counts as on the
            boundary (marginal, hence not stable).

        Returns
        -------
        bool
            True if asymptotically (BIBO) stable; False for eigenvalues on
            or inside the boundary and for lambda = 0.

        Raises
        ------
        ValueError
            If ``tol`` is negative.

        Notes
        -----
        Valid for every alpha > 0 (for alpha >= 2 nothing is stable). Cost
        O(n^3).

        References
        ----------
        Book §3.1.1, eqs. (3.10)-(3.11); Book §2.3.2.2, eq. (2.62).
        """
        tol = check_real("tol", tol, ge=0.0)
        lam = np.linalg.eigvals(self._A)
        if lam.size == 0:
            return True
        scale = max(1.0, float(np.max(np.abs(lam))))
        if np.any(np.abs(lam) <= 1e3 * _EPS * scale):
            return False
        return bool(np.all(np.abs(np.angle(lam)) > self.alpha * math.pi / 2 + tol))

    def __call__(self, s: ArrayLike | complex) -> Any:
        """Evaluate the transfer matrix C (s^alpha I - A)^{-1} B + D.

        Parameters
        ----------
        s : complex or array_like of complex
            Finite points.

        Returns
        -------
        complex or numpy.ndarray of complex
            For SISO the shape of ``s``; otherwise shape ``s.shape + (p, m)``.

        Raises
        ------
        ValueError
            If ``s`` is not finite.

        Notes
        -----
        One batched linear solve per point, O(N n^3).

        References
        ----------
        Book §3.1, eq. (3.7).
        """
        scalar = np.ndim(s) == 0
        z = as_complex_array("s", s, ndim=None) + 0j
        lam = FPoly._raw(np.ones(1), np.array([self.alpha]), np.zeros(1))._eval(z.ravel())
        n = self.nstates
        if n:
            M = lam[:, None, None] * np.eye(n) - self._A
            with np.errstate(all="ignore"):
                X = np.linalg.solve(M, np.broadcast_to(self._B, (lam.size, *self._B.shape)))
            G = self._C @ X + self._D
        else:
            G = np.broadcast_to(self._D, (lam.size, *self._D.shape)).astype(complex)
        G = np.asarray(G, dtype=complex).reshape((*z.shape, self.noutputs, self.ninputs))
        if self.issiso():
            G = G[..., 0, 0]
            return complex(G) if scalar else G
        return G

    def frequency_response(self, omega: ArrayLike) -> Any:
        """Complex response G(j omega).

        Parameters
        ----------
        omega : array_like of float
            Frequencies in rad/s, >= 0.

        Returns
        -------
        numpy.ndarray of complex
            As :meth:`__call__` at s = j omega.

        Raises
        ------
        ValueError
            If a frequency is negative or not finite.

        References
        ----------
        Book §3.1, eq. (3.7).
        """
        w = np.asarray(omega, dtype=float)
        if not np.all(np.isfinite(w)) or np.any(w < 0):
            raise ValueError("omega must contain finite values >= 0")
        return self(1j * w)

    def dcgain(self) -> Any:
        """Steady-state gain -C A^{-1} B + D.

        Returns
        -------
        float or numpy.ndarray
            A float for SISO, a (p, m) array otherwise; +-inf entries when A
            is singular (an integrating mode).

        References
        ----------
        Book §3.1, eq. (3.7) at s = 0.
        """
        from .fotf import FOTF

        g = self.to_fotf()
        if isinstance(g, FOTF):
            return g.dcgain()
        return np.array([[gij.dcgain() for gij in row] for row in g])

    # ----------------------------------------------------------- conversions
    def to_fotf(self) -> Any:
        """Transfer function(s) C (lambda I - A)^{-1} B + D, lambda = s^alpha.

        Returns
        -------
        FOTF or list of list of FOTF
            One FOTF for SISO; ``G[i][j]`` from input j to output i for MIMO.

        Raises
        ------
        ValueError
            If a complex realization does not give real coefficients.

        Notes
        -----
        Characteristic polynomials by ``scipy.signal.ss2tf`` (eigenvalue
        based, O(n^3)); round-off coefficients below 1e3 n eps of the largest
        are dropped. No pole-zero cancellation (as ``control.ss2tf``).

        References
        ----------
        Book §3.1, eq. (3.7); Book §3.1.1, eq. (3.8).
        """
        from scipy import signal

        from .fotf import FOTF

        n, m, p = self.nstates, self.ninputs, self.noutputs
        rows: list[list[FOTF]] = [[] for _ in range(p)]
        for j in range(m):
            if n == 0:
                num = self._D[:, j : j + 1].astype(complex)
                den = np.ones(1, dtype=complex)
            else:
                num, den = signal.ss2tf(self._A, self._B, self._C, self._D, input=j)
            num = np.atleast_2d(np.asarray(num, dtype=complex))
            den = np.asarray(den, dtype=complex).ravel()
            scale = max(float(np.max(np.abs(num))), float(np.max(np.abs(den))), 1e-300)
            tol = 1e3 * max(n, 1) * _EPS * scale
            if np.any(np.abs(num.imag) > tol) or np.any(np.abs(den.imag) > tol):
                raise ValueError("the realization does not give real transfer functions")
            numr = np.where(np.abs(num.real) <= tol, 0.0, num.real)
            denr = np.where(np.abs(den.real) <= tol, 0.0, den.real)
            orders = self.alpha * np.arange(denr.size - 1, -1, -1, dtype=float)
            for i in range(p):
                g = FOTF(numr[i], orders[-numr.shape[1] :], denr, orders)
                rows[i].append(g.simplify())
        if self.issiso():
            return rows[0][0]
        return rows

    def to_dict(self) -> dict[str, Any]:
        """JSON-compatible dictionary (see :mod:`focontrol.lti.serialize`).

        Returns
        -------
        dict
            Matrices as nested lists, alpha, x0 and the shape.

        References
        ----------
        Book §3.1.
        """
        from .serialize import foss_to_dict

        return foss_to_dict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> FOSS:
        """Rebuild a model written by :meth:`to_dict`.

        Parameters
        ----------
        data : dict
            The stored dictionary.

        Returns
        -------
        FOSS
            The model.

        Raises
        ------
        ValueError
            If a key or value is invalid.
        TypeError
            If ``data`` is not a dict.

        References
        ----------
        Book §3.1.
        """
        from .serialize import foss_from_dict

        return foss_from_dict(data)


def realize(g: FOTF, form: str = "controllable") -> FOSS:
    """Canonical commensurate state-space realization of a SISO FOTF.

    Parameters
    ----------
    g : FOTF
        Proper, delay-free, commensurate model.
    form : {"controllable", "observable", "modal"}, default "controllable"
        Companion form (3.13)-(3.15), its dual (3.16)-(3.22), or the modal
        form (3.23)-(3.26): diagonal for simple lambda-poles, Jordan blocks
        for repeated ones (complex when the poles are complex).

    Returns
    -------
    FOSS
        Realization with alpha = q (the base order; q > 1 is replaced by
        q/ceil(q) so that alpha <= 1) and n = deg den(lambda) states.

    Raises
    ------
    ValueError
        If ``form`` is unknown, or ``g`` has a delay, is improper in lambda,
        or is not commensurate within the degree bound.
    TypeError
        If ``g`` is not an FOTF.

    Notes
    -----
    With a(lambda) normalized to a_n = 1: controllable A is the companion
    matrix with last row -a_0..-a_{n-1}, B = e_n, C_k = b_k - b_n a_k,
    D = b_n; observable is the transpose. Modal uses the partial fractions
    of b/a in lambda (``scipy.signal.residue``). Cost O(n) for the
    companion forms and O(n^3) for modal.

    References
    ----------
    Book §3.1.2, eqs. (3.12)-(3.26); docs/errata.md E1.12
    (the penultimate entry of (3.21) is D^alpha x_{n-1}).
    """
    from scipy import signal

    from .fotf import FOTF

    if not isinstance(g, FOTF):
        raise TypeError(f"g must be an FOTF, got {type(g).__name__}")
    form = check_option("form", form, ("controllable", "modal", "observable"))
    h = g.simplify()
    if h.delay or h.has_loop_delay():
        raise ValueError(f"a state-space realization cannot hold the delay of {h!r}")
    orders = np.concatenate([h.num.orders, h.den.orders])
    q, msg = commensurate_base(orders)
    if q is None:
        raise ValueError(f"g must be commensurate for a state-space realization: {msg}")
    if q > 1 + ORDER_TOL:
        q = q / math.ceil(q - ORDER_TOL)
    b = lambda_polynomial(h.num, q) if not h.num.is_zero() else np.zeros(1)
    a = lambda_polynomial(h.den, q)
    n = a.size - 1
    if n > 2000:
        raise ValueError(f"the lambda-degree {n} is too high for a realization (q={q!r})")
    if b.size - 1 > n:
        raise ValueError(f"g must be proper in lambda = s^{q!r}: got {h!r}")
    if form in ("controllable", "observable") or n == 0:
        return _companion(b, a, q, form == "observable")
    lead = a[0]
    a = a / lead
    b = np.concatenate([np.zeros(n + 1 - b.size), b]) / lead
    r, p, k = signal.residue(b, a)
    blocks: list[tuple[complex, list[complex]]] = []
    i = 0
    ptol = 1e-3
    while i < p.size:
        j = i + 1
        while j < p.size and abs(p[j] - p[i]) <= ptol * max(1.0, abs(p[i])):
            j += 1
        blocks.append((complex(np.mean(p[i:j])), [complex(x) for x in r[i:j]]))
        i = j
    An = np.zeros((n, n), dtype=complex)
    Bn = np.zeros((n, 1), dtype=complex)
    Cn = np.zeros((1, n), dtype=complex)
    pos = 0
    for lam, res in blocks:
        mult = len(res)
        for t in range(mult):
            An[pos + t, pos + t] = lam
            if t < mult - 1:
                An[pos + t, pos + t + 1] = 1.0
            # state pos+t is U/(lambda - lam)^(mult - t): residue of that power
            Cn[0, pos + t] = res[mult - 1 - t]
        Bn[pos + mult - 1, 0] = 1.0
        pos += mult
    d = complex(k[0]) if np.size(k) else 0j
    if np.all(An.imag == 0) and np.all(Cn.imag == 0) and d.imag == 0:
        return FOSS(An.real, Bn.real, Cn.real, [[d.real]], q)
    return FOSS(An, Bn, Cn, [[d]], q)


def _companion(b: FloatArray, a: FloatArray, q: float, observable: bool = False) -> FOSS:
    """Controllable (or observable) companion realization of b(lambda)/a(lambda).

    ``b``, ``a``: highest power first, deg b <= deg a = n (Book eqs. (3.13)-(3.15)).
    """
    n = a.size - 1
    lead = a[0]
    a = a / lead
    b = np.concatenate([np.zeros(n + 1 - b.size), b]) / lead
    if n == 0:
        return FOSS(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[b[0]]], q)
    asc_a = a[::-1]  # a_0 .. a_n
    asc_b = b[::-1]
    bn = asc_b[n]
    cvec = asc_b[:n] - bn * asc_a[:n]
    A = np.zeros((n, n))
    A[np.arange(n - 1), np.arange(1, n)] = 1.0
    A[n - 1, :] = -asc_a[:n]
    B = np.zeros((n, 1))
    B[n - 1, 0] = 1.0
    C = cvec.reshape(1, n)
    if observable:
        return FOSS(A.T, C.T, B.T, [[bn]], q)
    return FOSS(A, B, C, [[bn]], q)


def _ab(name: str, sys: Any, other: Any, which: str) -> tuple[Any, Any]:
    if isinstance(sys, FOSS):
        if other is not None:
            raise ValueError(f"{which} must be None when the first argument is a FOSS")
        return sys.A, (sys.B if which == "B" else sys.C)
    if other is None:
        raise TypeError(f"{name} must be a FOSS, or pass both A and {which}")
    tmp = (
        FOSS(sys, other, np.zeros((1, np.shape(sys)[0])), 0, 1.0)
        if which == "B"
        else FOSS(sys, np.zeros((np.shape(sys)[0], 1)), other, 0, 1.0)
    )
    return tmp.A, (tmp.B if which == "B" else tmp.C)


def ctrb(sys: FOSS | ArrayLike, B: ArrayLike | None = None) -> np.ndarray[Any, Any]:
    """Controllability matrix [B, AB, ..., A^{n-1} B].

    Parameters
    ----------
    sys : FOSS or array_like
        A model, or the matrix A (then pass ``B``, python-control style).
    B : array_like, optional
        Input matrix when ``sys`` is A.

    Returns
    -------
    numpy.ndarray, shape (n, n m)
        The Kalman controllability matrix.

    Raises
    ------
    ValueError
        If the shapes do not match.
    TypeError
        If ``sys`` is neither a FOSS nor a matrix with ``B``.

    Notes
    -----
    The FO system is controllable iff this matrix has rank n (Book §3.3).
    Cost O(n^3 m).

    References
    ----------
    Book §3.3, eqs. (3.78)-(3.82).
    """
    A, Bm = _ab("sys", sys, B, "B")
    n = A.shape[0]
    cols = [Bm]
    for _ in range(n - 1):
        cols.append(A @ cols[-1])
    return np.hstack(cols) if cols else np.zeros((0, 0))


def obsv(sys: FOSS | ArrayLike, C: ArrayLike | None = None) -> np.ndarray[Any, Any]:
    """Observability matrix [C; CA; ...; C A^{n-1}].

    Parameters
    ----------
    sys : FOSS or array_like
        A model, or the matrix A (then pass ``C``).
    C : array_like, optional
        Output matrix when ``sys`` is A.

    Returns
    -------
    numpy.ndarray, shape (n p, n)
        The Kalman observability matrix.

    Raises
    ------
    ValueError
        If the shapes do not match.
    TypeError
        If ``sys`` is neither a FOSS nor a matrix with ``C``.

    Notes
    -----
    The FO system is observable iff this matrix has rank n (Book §3.4).
    Cost O(n^3 p).

    References
    ----------
    Book §3.4, eq. (3.100).
    """
    A, Cm = _ab("sys", sys, C, "C")
    n = A.shape[0]
    rows = [Cm]
    for _ in range(n - 1):
        rows.append(rows[-1] @ A)
    return np.vstack(rows) if rows else np.zeros((0, 0))


def _rank(M: np.ndarray[Any, Any], tol: float | None) -> int:
    if M.size == 0:
        return 0
    return int(np.linalg.matrix_rank(M, tol=tol))


def _full_rank(
    sys: FOSS, tol: float | None, matrix: Callable[[FOSS], np.ndarray[Any, Any]]
) -> bool:
    """Check the arguments of a Kalman rank test; rank matrix(sys) == n."""
    if not isinstance(sys, FOSS):
        raise TypeError(f"sys must be a FOSS, got {type(sys).__name__}")
    if tol is not None:
        tol = check_real("tol", tol, ge=0.0)
    return _rank(matrix(sys), tol) == sys.nstates


def is_controllable(sys: FOSS, tol: float | None = None) -> bool:
    """Kalman rank test rank[B, AB, ...] = n (Book §3.3).

    Parameters
    ----------
    sys : FOSS
        The model.
    tol : float, optional
        Singular-value threshold (default numpy's max(shape) eps sigma_max).

    Returns
    -------
    bool
        True if controllable.

    Raises
    ------
    TypeError
        If ``sys`` is not a FOSS.
    ValueError
        If ``tol`` is negative.

    Notes
    -----
    Rank by SVD, O(n^3 m).

    References
    ----------
    Book §3.3, eq. (3.80) and the rank criterion after it.
    """
    return _full_rank(sys, tol, ctrb)


def is_observable(sys: FOSS, tol: float | None = None) -> bool:
    """Kalman rank test rank[C; CA; ...] = n (Book §3.4).

    Parameters
    ----------
    sys : FOSS
        The model.
    tol : float, optional
        Singular-value threshold (default numpy's).

    Returns
    -------
    bool
        True if observable.

    Raises
    ------
    TypeError
        If ``sys`` is not a FOSS.
    ValueError
        If ``tol`` is negative.

    Notes
    -----
    Rank by SVD, O(n^3 p).

    References
    ----------
    Book §3.4, eq. (3.100) and the rank criterion after it.
    """
    return _full_rank(sys, tol, obsv)
