"""Discrete-time fractional-order state space (Book §3.5-3.9).

The GL discretization of D^alpha x = A x + B u with sampling period T,
Book eqs. (3.108)-(3.110),

    sum_{i=0}^{k+1} c_i x(k+1-i) = T^alpha (A x(k) + B u(k)),
    c_i = (-1)^i binom(alpha, i)   (GL weights, c_0 = 1, c_1 = -alpha),

i.e. x(k+1) = (A T^alpha + alpha I) x(k) - sum_{i>=2} c_i x(k+1-i) + B
T^alpha u(k), with y(k) = C x(k) + D u(k) (eq. (3.107)).

Initial state (docs/errata.md E1.28): the book's recursion
gives x(0) Riemann-Liouville/GL semantics, and its free response does not
converge to the Caputo response E_alpha(A t^alpha) x(0) of §3.2 as T -> 0
(0.01354 instead of 0.42758 for a = -1, alpha = 0.5, t = 1, T = 1e-2). The
default here is the Caputo semantics: the GL sum acts on x - x(0), which
gives 0.42676 (T = 1e-2) and 0.42750 (T = 1e-3). ``semantics="rl"`` keeps
the book's model.

Simulation is not a Python loop over k: in the complex Schur basis of A the
recursion is a triangular set of scalar lower-triangular Toeplitz systems,
one per state, each solved with the shared kernel
:func:`focontrol.special.toeplitz_lower_solve` (O(n^2 N + n N log^2 N)).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import control
import numpy as np
import scipy.linalg as sla

from .._typing import ArrayLike, FloatArray
from .._validation import as_float_array, check_int, check_option, check_real
from ..lti import FOSS
from ..special.convolution import toeplitz_lower_solve
from ..special.weights import gl_weights

__all__ = ["DiscreteFOSS", "DiscreteStability"]

_SEMANTICS = ("caputo", "rl")


@dataclass(frozen=True)
class DiscreteStability:
    """Result of :meth:`DiscreteFOSS.stability`.

    Attributes
    ----------
    stable : bool
        Exact verdict: every eigenvalue mu = lambda T^alpha of A T^alpha lies
        strictly inside the curve (1 - e^{j theta})^alpha e^{-j theta}
        (winding-number test), i.e. the characteristic function
        (1 - z)^alpha - mu z has no zero in the closed unit disc.
    criterion1_radius : float
        Spectral radius of the truncated expanded matrix A~_L (Criterion 1,
        eq. (3.133)); ill-conditioned: tends to 1 as L grows for stable
        systems with 0 < alpha < 1 (docs/errata.md E1.25).
    L : int
        Truncation length used for Criterion 1.
    norm_G : float
        Spectral norm ||A T^alpha + alpha I||_2 (an induced norm, as
        Criteria 2-3 need; docs/errata.md E1.25).
    radius : float
        Limit stability radius of Criteria 2-3 (Remark 3.13): alpha for
        0 < alpha < 1, 2 - alpha for 1 <= alpha <= 2.
    criterion3 : bool
        Sufficient condition norm_G < radius.
    margin : float
        Smallest distance of an eigenvalue mu to the stability boundary
        curve (negative if outside), in units of mu.
    message : str
        Summary.
    """

    stable: bool
    criterion1_radius: float
    L: int
    norm_G: float
    radius: float
    criterion3: bool
    margin: float
    message: str


class DiscreteFOSS:
    """GL discrete-time FO state space x(k+1) = ... (Book eq. (3.109)).

    Parameters
    ----------
    A, B, C, D : array_like
        Real state-space matrices, shapes (n, n), (n, m), (p, n), (p, m)
        (vectors and scalars as for :class:`focontrol.FOSS`).
    alpha : float
        Commensurate order, 0 < alpha <= 2.
    T : float
        Sampling period, T > 0.

    Returns
    -------
    DiscreteFOSS
        The model (immutable).

    Raises
    ------
    ValueError
        If a shape does not match, a value is not finite, alpha is outside
        (0, 2] or T <= 0.
    TypeError
        If a matrix is not numeric or complex.

    Notes
    -----
    Methods: :meth:`simulate`, :meth:`transition_matrices` (Phi(k), eqs.
    (3.117)-(3.122)), :meth:`caputo_transition_matrices`, :meth:`stability`,
    :meth:`is_stable`, :meth:`reachability_matrix`, :meth:`is_reachable`,
    :meth:`is_controllable`, :meth:`observability_matrix`,
    :meth:`is_observable`. First order in T as a discretization of the
    continuous model (Caputo semantics).

    References
    ----------
    Book §3.5-3.9, eqs. (3.107)-(3.161); docs/errata.md E1.18,
    E1.25, E1.26, E1.28.

    Examples
    --------
    >>> sys = DiscreteFOSS([[-1.0]], [[1.0]], [[1.0]], [[0.0]], 0.5, 1e-2)
    >>> r = sys.simulate(np.zeros(101), x0=[1.0])
    >>> round(float(r.outputs[-1]), 5)  # Caputo, t = 1
    0.42676
    """

    __slots__ = ("_A", "_B", "_C", "_D", "_T", "_alpha")

    _A: FloatArray
    _B: FloatArray
    _C: FloatArray
    _D: FloatArray
    _alpha: float
    _T: float

    def __init__(
        self, A: ArrayLike, B: ArrayLike, C: ArrayLike, D: ArrayLike, alpha: float, T: float
    ) -> None:
        al = check_real("alpha", alpha, gt=0.0, le=2.0)
        tt = check_real("T", T, gt=0.0)
        cont = FOSS(A, B, C, D, al)  # shape checks
        for name, mat in (("A", cont.A), ("B", cont.B), ("C", cont.C), ("D", cont.D)):
            if np.iscomplexobj(mat):
                raise TypeError(f"{name} must be real, got a complex matrix")
        vals = (
            np.array(cont.A, dtype=float),
            np.array(cont.B, dtype=float),
            np.array(cont.C, dtype=float),
            np.array(cont.D, dtype=float),
        )
        for v in vals:
            v.setflags(write=False)
        for k, v in zip(("_A", "_B", "_C", "_D"), vals, strict=True):
            object.__setattr__(self, k, v)
        object.__setattr__(self, "_alpha", al)
        object.__setattr__(self, "_T", tt)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError("DiscreteFOSS is immutable")

    @classmethod
    def from_foss(cls, sys: FOSS, T: float) -> DiscreteFOSS:
        """GL discretization of a continuous FOSS with period T.

        Parameters
        ----------
        sys : FOSS
            Real continuous model.
        T : float
            Sampling period, T > 0.

        Returns
        -------
        DiscreteFOSS
            Same matrices and order.

        Raises
        ------
        TypeError
            If ``sys`` is not a FOSS or is complex.
        ValueError
            If T <= 0 or alpha > 2.

        Notes
        -----
        O(n^2).

        References
        ----------
        Book §3.5.2, eqs. (3.108)-(3.110).
        """
        if not isinstance(sys, FOSS):
            raise TypeError(f"sys must be a FOSS, got {type(sys).__name__}")
        return cls(sys.A, sys.B, sys.C, sys.D, sys.alpha, T)

    # ---------------------------------------------------------------- access
    @property
    def A(self) -> FloatArray:
        """State matrix."""
        return self._A

    @property
    def B(self) -> FloatArray:
        """Input matrix."""
        return self._B

    @property
    def C(self) -> FloatArray:
        """Output matrix."""
        return self._C

    @property
    def D(self) -> FloatArray:
        """Feedthrough matrix."""
        return self._D

    @property
    def alpha(self) -> float:
        """Commensurate order."""
        return self._alpha

    @property
    def T(self) -> float:
        """Sampling period."""
        return self._T

    @property
    def dt(self) -> float:
        """Sampling period (python-control's name)."""
        return self._T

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

    @property
    def G(self) -> FloatArray:
        """The matrix A T^alpha + alpha I of eq. (3.109)."""
        return np.asarray(self._A * self._T**self._alpha + self._alpha * np.eye(self.nstates))

    def __repr__(self) -> str:
        return (
            f"DiscreteFOSS(nstates={self.nstates}, ninputs={self.ninputs}, "
            f"noutputs={self.noutputs}, alpha={self._alpha!r}, T={self._T!r})"
        )

    # ------------------------------------------------------------ recursion
    def _solve(self, rhs: np.ndarray[Any, Any]) -> np.ndarray[Any, Any]:
        """Solve sum_i c_i v(k-i) - T^a A v(k-1) = rhs(k), rhs shape (n, r, N)."""
        n = self.nstates
        N = rhs.shape[-1]
        ta = self._T**self._alpha
        w = gl_weights(self._alpha, N).astype(complex)
        tmat, q = sla.schur(self._A.astype(complex), output="complex")
        rt = np.einsum("ji,jrk->irk", q.conj(), rhs.astype(complex))
        v = np.zeros_like(rt)
        for r in range(n - 1, -1, -1):
            b = rt[r].copy()
            if r < n - 1:
                acc = np.einsum("j,jrk->rk", tmat[r, r + 1 :], v[r + 1 :])
                b[:, 1:] += ta * acc[:, :-1]
            c = w.copy()
            if N > 1:
                c[1] -= ta * tmat[r, r]
            v[r] = toeplitz_lower_solve(c, b)
        out = np.einsum("ij,jrk->irk", q, v)
        return np.asarray(out.real)

    def _states(self, u: np.ndarray[Any, Any], x0: FloatArray, semantics: str) -> FloatArray:
        """States x(k), shape (n, N)."""
        n = self.nstates
        N = u.shape[1]
        ta = self._T**self._alpha
        f = ta * (self._B @ u)  # (n, N): forcing at step k -> row k + 1
        rhs = np.zeros((n, 1, N))
        if semantics == "caputo":
            rhs[:, 0, 1:] = f[:, :-1] + ta * (self._A @ x0)[:, None]
            return np.asarray(self._solve(rhs)[:, 0, :] + x0[:, None])
        rhs[:, 0, 0] = x0
        rhs[:, 0, 1:] = f[:, :-1]
        return np.asarray(self._solve(rhs)[:, 0, :])

    def simulate(
        self,
        inputs: ArrayLike,
        x0: ArrayLike | None = None,
        *,
        semantics: str = "caputo",
    ) -> control.TimeResponseData:
        """Simulate the discrete model for the input samples u(0..N-1).

        Parameters
        ----------
        inputs : array_like, shape (N,) or (m, N)
            Input samples u(k).
        x0 : array_like, shape (n,), optional
            Initial state x(0); default zeros.
        semantics : {"caputo", "rl"}, default "caputo"
            ``"caputo"``: the GL sum acts on x - x(0) (consistent with the
            continuous Caputo model as T -> 0). ``"rl"``: the book's
            recursion (3.109) as printed.

        Returns
        -------
        control.TimeResponseData
            Time k T, outputs y(k) (shape (N,) for one output), states x(k)
            (shape (n, N)), inputs.

        Raises
        ------
        ValueError
            If ``inputs`` or ``x0`` has the wrong shape or ``semantics`` is
            unknown.

        Notes
        -----
        Exactly the recursion (3.109) (to rounding), computed as triangular
        Toeplitz solves in the Schur basis of A: O(n^2 N + n N log^2 N).
        Caputo semantics: free response error O(T) against E_alpha(A
        t^alpha) x0 (0.42676 at T = 1e-2, 0.42750 at T = 1e-3 for a = -1,
        alpha = 0.5, t = 1; exact 0.42758).

        References
        ----------
        Book §3.5.2, eqs. (3.107)-(3.110), §3.6 eq. (3.130);
        docs/errata.md E1.28.
        """
        sem = check_option("semantics", semantics, _SEMANTICS)
        u = as_float_array("inputs", inputs, ndim=None)
        m = self.ninputs
        if u.ndim == 1 and m == 1:
            u = u.reshape(1, -1)
        if u.ndim != 2 or u.shape[0] != m or u.shape[1] < 1:
            raise ValueError(f"inputs must have shape (N,) or ({m}, N), got {u.shape}")
        x = self._x0(x0)
        xs = self._states(u, x, sem)
        y = self._C @ xs + self._D @ u
        t = np.arange(u.shape[1]) * self._T
        return control.TimeResponseData(
            t,
            y,
            states=xs,
            inputs=u,
            issiso=self.ninputs == 1 and self.noutputs == 1,
            title=f"Simulation of {self!r} ({sem} initial state)",
            sysname="DiscreteFOSS",
        )

    def _x0(self, x0: Any) -> FloatArray:
        n = self.nstates
        if x0 is None:
            return np.zeros(n)
        arr = as_float_array("x0", x0, ndim=None)
        if arr.shape not in ((n,), (n, 1)):
            raise ValueError(f"x0 must have shape ({n},), got {arr.shape}")
        return arr.reshape(n)

    def transition_matrices(self, K: int) -> FloatArray:
        """Pseudo-transition matrices Phi(0..K) of the book's recursion.

        Parameters
        ----------
        K : int
            Largest index, K >= 0.

        Returns
        -------
        numpy.ndarray, shape (K + 1, n, n)
            Phi(0) = I, Phi(1) = G, Phi(k+1) = G Phi(k) - sum_{i=2}^{k+1}
            c_i Phi(k+1-i) (eqs. (3.117)-(3.122)), so that x(k) = Phi(k) x(0)
            + sum_{i<k} Phi(k-1-i) B T^alpha u(i) (eq. (3.130), RL semantics).

        Raises
        ------
        ValueError
            If K < 0.

        Notes
        -----
        Phi(k) is a polynomial in A (it commutes with A). No semigroup
        property (Remark 3.10). O(n^3 K log^2 K) via Toeplitz solves.
        Errata: (3.125), (3.127)-(3.129) print B T^alpha Phi(.), read
        Phi(.) B T^alpha (docs/errata.md E1.18).

        References
        ----------
        Book §3.6, eqs. (3.117)-(3.130).
        """
        k = check_int("K", K, ge=0)
        n = self.nstates
        rhs = np.zeros((n, n, k + 1))
        rhs[:, :, 0] = np.eye(n)
        v = self._solve(rhs)  # (n, n, K+1): column r = Phi(k) e_r
        return np.ascontiguousarray(v.transpose(2, 0, 1))

    def caputo_transition_matrices(self, K: int) -> FloatArray:
        """Free-response matrices Psi(k) with x(k) = Psi(k) x(0), Caputo.

        Parameters
        ----------
        K : int
            Largest index, K >= 0.

        Returns
        -------
        numpy.ndarray, shape (K + 1, n, n)
            Psi(k) = I + sum_{i<k} Phi(i) T^alpha A, the discrete counterpart
            of E_alpha(A t^alpha) (Book eq. (3.47)).

        Raises
        ------
        ValueError
            If K < 0.

        Notes
        -----
        Psi(k) -> E_alpha(A (kT)^alpha) as T -> 0 with kT fixed, O(T);
        Phi(k) does not (docs/errata.md E1.28). Cost as
        :meth:`transition_matrices`.

        References
        ----------
        Book §3.2 eq. (3.47), §3.6 eq. (3.130); docs/errata.md E1.28.
        """
        phi = self.transition_matrices(K)
        ta = self._T**self._alpha
        out = np.empty_like(phi)
        out[0] = np.eye(self.nstates)
        if K > 0:
            out[1:] = np.eye(self.nstates) + np.cumsum(phi[:-1] @ (ta * self._A), axis=0)
        return out

    # ------------------------------------------------------------ stability
    def _boundary(self, npts: int = 4096) -> np.ndarray[Any, Any]:
        """Closed stability-boundary curve (1 - e^{j th})^a e^{-j th}."""
        # dense near th = 0, 2 pi where the curve passes through 0
        g = np.geomspace(1e-9, math.pi, npts // 2)
        th = np.concatenate([g, 2 * math.pi - g[::-1]])
        z = np.exp(1j * th)
        curve = np.exp(self._alpha * np.log(1.0 - z)) / z
        return np.concatenate([[0j], curve, [0j]])

    def stability(self, L: int = 100) -> DiscreteStability:
        """Stability verdict and the book's criteria 1-3.

        Parameters
        ----------
        L : int, default 100
            Truncation length of the expanded matrix A~ for Criterion 1.

        Returns
        -------
        DiscreteStability
            ``stable`` (exact test), Criterion 1's spectral radius, the
            norm and radius of Criteria 2-3, and the margin.

        Raises
        ------
        ValueError
            If L < 2.

        Notes
        -----
        Exact test: x(k) -> 0 for every x(0) iff, for each eigenvalue lambda
        of A, (1 - z)^alpha - lambda T^alpha z != 0 on |z| <= 1, i.e. mu =
        lambda T^alpha lies strictly inside the image of the unit circle
        under (1 - z)^alpha / z (for alpha = 1 the forward-Euler disc |mu +
        1| < 1); winding number on 4096 points. Criterion 1 (eq. (3.133)) is
        reported for comparison only: for stable systems with 0 < alpha < 1
        the spectral radius of A~_L tends to 1 from below as L grows (0.706,
        0.894, 0.969, 0.990 at L = 5, 20, 100, 400 for a = -1, T = 0.1,
        alpha = 0.5), because the memory decays algebraically; it is not a
        norm, and truncation decides the verdict near the margin. Criteria
        2-3 use the spectral norm (an induced norm) and are sufficient only.
        O(n^3 + (n L)^3).

        References
        ----------
        Book §3.7, eqs. (3.131)-(3.143), Remark 3.13; docs/errata.md
        E1.25.
        """
        ll = check_int("L", L, ge=2)
        al = self._alpha
        n = self.nstates
        ta = self._T**al
        mu = np.linalg.eigvals(self._A) * ta
        curve = self._boundary()
        margins = []
        stable = True
        for m in mu:
            d = curve - m
            ang = np.angle(d[1:] / d[:-1])
            wind = round(float(np.sum(ang)) / (2 * math.pi))
            dist = float(np.min(np.abs(d)))
            inside = wind != 0 and dist > 1e-12
            stable &= inside
            margins.append(dist if inside else -dist)
        # Criterion 1: spectral radius of the truncated block companion matrix
        c = gl_weights(al, ll + 1)
        big = np.zeros((n * ll, n * ll))
        big[:n, :n] = self.G
        for i in range(2, ll + 1):
            big[:n, n * (i - 1) : n * i] = -c[i] * np.eye(n)
        big[n:, :-n] = np.eye(n * (ll - 1))
        rho = float(np.max(np.abs(np.linalg.eigvals(big))))
        norm_g = float(np.linalg.norm(self.G, 2))
        radius = al if al < 1 else 2.0 - al
        crit3 = norm_g < radius
        verdict = "asymptotically stable" if stable else "not asymptotically stable"
        msg = (
            f"{verdict} (exact test); Criterion 1 spectral radius {rho:.4g} at L={ll} "
            f"(ill-conditioned, informative only); Criterion 3 ||G||_2 = {norm_g:.4g} "
            f"{'<' if crit3 else '>='} {radius:.4g}"
        )
        return DiscreteStability(
            bool(stable), rho, ll, norm_g, radius, bool(crit3), float(min(margins)), msg
        )

    def is_stable(self) -> bool:
        """Return True if the discrete model is asymptotically stable.

        Returns
        -------
        bool
            ``self.stability().stable``.

        Notes
        -----
        Exact winding-number test of :meth:`stability`; O(n^3).

        References
        ----------
        Book §3.7; docs/errata.md E1.25.
        """
        return self.stability(L=2).stable

    # ------------------------------------------------- reachability / obsv
    def _horizon(self, N: int | None) -> int:
        return self.nstates if N is None else check_int("N", N, ge=1)

    def reachability_matrix(self, N: int | None = None, *, kind: str = "phi") -> FloatArray:
        """Reachability matrix over N steps (Criteria 1 and 2).

        Parameters
        ----------
        N : int, optional
            Number of steps, N >= 1; default n.
        kind : {"phi", "kalman"}, default "phi"
            ``"phi"``: [Phi(0) B, ..., Phi(N-1) B] (eq. (3.145));
            ``"kalman"``: [B, A B, ..., A^(N-1) B] (eq. (3.146)).

        Returns
        -------
        numpy.ndarray, shape (n, N m)
            The matrix.

        Raises
        ------
        ValueError
            If N < 1 or ``kind`` is unknown.

        Notes
        -----
        Both have the same rank (Phi(k) B = T^(k alpha) A^k B + earlier
        columns, eqs. (3.147)-(3.149)). O(n^3 N log^2 N).

        References
        ----------
        Book §3.8, eqs. (3.144)-(3.149).
        """
        nn = self._horizon(N)
        kd = check_option("kind", kind, ("kalman", "phi"))
        if kd == "kalman":
            cols = [self._B]
            for _ in range(nn - 1):
                cols.append(self._A @ cols[-1])
            return np.hstack(cols)
        phi = self.transition_matrices(nn - 1)
        return np.hstack([phi[k] @ self._B for k in range(nn)])

    def is_reachable(self, N: int | None = None, tol: float | None = None) -> bool:
        """Return True if every state is reachable from 0 in N steps.

        Parameters
        ----------
        N : int, optional
            Number of steps (default n; N >= n is needed).
        tol : float, optional
            Rank tolerance (numpy's default).

        Returns
        -------
        bool
            rank [Phi(0) B .. Phi(N-1) B] == n.

        Notes
        -----
        Singular values, O(n^2 N m).

        References
        ----------
        Book §3.8, Definition 3.14, eq. (3.145).
        """
        return int(np.linalg.matrix_rank(self.reachability_matrix(N), tol)) == self.nstates

    def is_controllable(self, N: int | None = None, tol: float | None = None) -> bool:
        """Return True if every x(0) can be driven to 0 in N steps.

        Parameters
        ----------
        N : int, optional
            Number of steps (default n).
        tol : float, optional
            Rank tolerance (numpy's default).

        Returns
        -------
        bool
            range Phi(N) is contained in range [Phi(0) B .. Phi(N-1) B]
            (book semantics for x(0)).

        Notes
        -----
        The book states "iff full rank" (eqs. (3.150)-(3.152)); full rank is
        sufficient, and the range inclusion tested here is the exact
        condition (differs when Phi(N) is singular, docs/errata.md
        E1.26). O(n^3 N log^2 N).

        References
        ----------
        Book §3.8, Definition 3.15, eqs. (3.150)-(3.152).
        """
        nn = self._horizon(N)
        r = self.reachability_matrix(nn)
        phi_n = self.transition_matrices(nn)[nn]
        rk = int(np.linalg.matrix_rank(r, tol))
        return int(np.linalg.matrix_rank(np.hstack([r, phi_n]), tol)) == rk

    def observability_matrix(self, N: int | None = None, *, kind: str = "phi") -> FloatArray:
        """Observability matrix over N steps (Criteria 1 and 2).

        Parameters
        ----------
        N : int, optional
            Number of steps, N >= 1; default n.
        kind : {"phi", "kalman"}, default "phi"
            ``"phi"``: [C Phi(0); ..; C Phi(N-1)] (eq. (3.153));
            ``"kalman"``: [C; C A; ..; C A^(N-1)] (eq. (3.158)).

        Returns
        -------
        numpy.ndarray, shape (N p, n)
            The matrix.

        Raises
        ------
        ValueError
            If N < 1 or ``kind`` is unknown.

        Notes
        -----
        Same rank for both kinds (eqs. (3.159)-(3.161)). O(n^3 N log^2 N).

        References
        ----------
        Book §3.9, eqs. (3.153)-(3.161).
        """
        nn = self._horizon(N)
        kd = check_option("kind", kind, ("kalman", "phi"))
        if kd == "kalman":
            rows = [self._C]
            for _ in range(nn - 1):
                rows.append(rows[-1] @ self._A)
            return np.vstack(rows)
        phi = self.transition_matrices(nn - 1)
        return np.vstack([self._C @ phi[k] for k in range(nn)])

    def is_observable(self, N: int | None = None, tol: float | None = None) -> bool:
        """Return True if x(0) is determined by y(0..N-1) and u.

        Parameters
        ----------
        N : int, optional
            Number of steps (default n).
        tol : float, optional
            Rank tolerance (numpy's default).

        Returns
        -------
        bool
            rank [C Phi(0); ..; C Phi(N-1)] == n.

        Notes
        -----
        Singular values, O(n^2 N p).

        References
        ----------
        Book §3.9, Definition 3.16, eq. (3.153).
        """
        return int(np.linalg.matrix_rank(self.observability_matrix(N), tol)) == self.nstates
