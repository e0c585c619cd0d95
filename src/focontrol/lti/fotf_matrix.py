"""MIMO fractional-order transfer matrices with named signals (Book §2.3, §3, §13.2).

:class:`FOTFMatrix` holds a p x m array of SISO :class:`~focontrol.lti.FOTF`
entries, G[i][j] from input j to output i, with python-control's signal
naming (``inputs=``/``outputs=``, default ``u[j]``/``y[i]``). It is what
Xue's toolbox calls an ``mfotf`` object (Book §13.2): the algebra is the
matrix algebra of the entries (exact for quasi-polynomials, as the SISO
interconnections), the analysis reuses the SISO routes entry by entry where
that is exact (stability, H2 norm, time responses) and works on the whole
matrix where it is not (H-infinity norm and singular values, transmission
zeros on a minimal commensurate realization).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .._typing import ArrayLike, ComplexArray, FloatArray
from .._validation import as_complex_array
from .commensurate import commensurate_base, lambda_polynomial, principal_sheet_roots
from .foss import FOSS, _companion
from .fotf import FOTF
from .fpoly import ORDER_TOL

if TYPE_CHECKING:
    from ..analysis.stability import StabilityReport

__all__ = ["FOTFMatrix", "append", "mimo_interconnect", "mimo_parallel", "mimo_series"]

_MAX_INVERT = 8  # largest matrix inverted symbolically (Laplace expansion)


def _entry(x: Any, where: str) -> FOTF:
    from ._coerce import as_fotf

    return as_fotf(x, where)


def _names(arg: Any, n: int, prefix: str, what: str) -> list[str]:
    """Signal names from python-control's forms: None, int, str or list of str."""
    if arg is None:
        return [f"{prefix}[{i}]" for i in range(n)]
    if isinstance(arg, (int, np.integer)) and not isinstance(arg, bool):
        if int(arg) != n:
            raise ValueError(f"{what}={int(arg)} does not match the {n} {what} of the matrix")
        return [f"{prefix}[{i}]" for i in range(n)]
    if isinstance(arg, str):
        arg = [arg] if n == 1 else [f"{arg}[{i}]" for i in range(n)]
    names = list(arg)
    if len(names) != n or not all(isinstance(s, str) for s in names):
        raise ValueError(f"{what} must be {n} signal name(s) (str), got {arg!r}")
    if len(set(names)) != n:
        raise ValueError(f"{what} names must be distinct, got {names}")
    return names


class FOTFMatrix:
    """Transfer matrix of FO transfer functions with named inputs and outputs.

    Parameters
    ----------
    data : nested list, FOTF, str, number, FOSS or FOTFMatrix
        Rows of entries (FOTF, model strings such as ``"1/(s^0.5+1)"``,
        numbers, python-control SISO systems); a single entry gives a 1 x 1
        matrix; a FOSS gives its transfer matrix C (s^alpha I - A)^-1 B + D.
    inputs : int, str or list of str, optional
        Input signal names (python-control convention; default ``u[j]``;
        a str ``"r"`` names several inputs ``r[0]``, ``r[1]``, ...).
    outputs : int, str or list of str, optional
        Output signal names (default ``y[i]``).
    name : str, optional
        System name used in labels and interconnections.

    Raises
    ------
    TypeError
        If an entry has an unsupported type.
    ValueError
        If the rows are ragged or empty, or the names do not fit.

    Notes
    -----
    Entries are stored simplified; G[i][j] maps input j to output i.

    References
    ----------
    Book §2.3 and §3.1, eq. (3.7) (transfer matrices of FO systems);
    Book §13.2.1 (MIMO ``fotf`` objects, ``mfotf``).

    Examples
    --------
    >>> import focontrol as foc
    >>> G = foc.FOTFMatrix([["1/(s^0.5+1)", 0], [1, "2/(s^1.5+1)"]],
    ...                    inputs=["u1", "u2"], outputs=["y1", "y2"])
    >>> G.shape
    (2, 2)
    >>> G["y2", "u2"]
    2/(s^1.5 + 1)
    """

    def __init__(
        self,
        data: Any,
        *,
        inputs: Any = None,
        outputs: Any = None,
        name: str | None = None,
    ) -> None:
        rows = self._rows(data)
        self._tfs: list[list[FOTF]] = rows
        p, m = len(rows), len(rows[0])
        din = dout = None
        if isinstance(data, FOTFMatrix):
            din, dout = data.input_labels, data.output_labels
        self.input_labels: list[str] = _names(
            inputs if inputs is not None else din, m, "u", "inputs"
        )
        self.output_labels: list[str] = _names(
            outputs if outputs is not None else dout, p, "y", "outputs"
        )
        if name is not None and not isinstance(name, str):
            raise TypeError(f"name must be a str, got {type(name).__name__}")
        self.name: str = name if name is not None else f"sys{id(self) % 100000}"

    @staticmethod
    def _rows(data: Any) -> list[list[FOTF]]:
        if isinstance(data, FOTFMatrix):
            return [list(r) for r in data._tfs]
        if isinstance(data, FOSS):
            g = data.to_fotf()
            return [[g]] if isinstance(g, FOTF) else [list(r) for r in g]
        if isinstance(data, np.ndarray):
            data = data.tolist() if data.ndim == 2 else data
        if not isinstance(data, (list, tuple)):
            return [[_entry(data, "data")]]
        if len(data) == 0:
            raise ValueError("data must have at least one row")
        if not all(isinstance(r, (list, tuple)) for r in data):
            data = [data]  # one row
        m = len(data[0])
        if m == 0 or any(len(r) != m for r in data):
            raise ValueError(
                f"data rows must be non-empty and of equal length, got lengths "
                f"{[len(r) for r in data]}"
            )
        return [
            [_entry(x, f"data[{i}][{j}]").simplify() for j, x in enumerate(r)]
            for i, r in enumerate(data)
        ]

    # ------------------------------------------------------------ basics
    @property
    def noutputs(self) -> int:
        """Number of outputs p."""
        return len(self._tfs)

    @property
    def ninputs(self) -> int:
        """Number of inputs m."""
        return len(self._tfs[0])

    @property
    def shape(self) -> tuple[int, int]:
        """(noutputs, ninputs)."""
        return self.noutputs, self.ninputs

    @property
    def tfs(self) -> list[list[FOTF]]:
        """The entries as a list of rows (a copy)."""
        return [list(r) for r in self._tfs]

    def issiso(self) -> bool:
        """Return True for a 1 x 1 matrix.

        Returns
        -------
        bool
            Whether the matrix has one input and one output.
        """
        return self.shape == (1, 1)

    def __iter__(self) -> Iterator[list[FOTF]]:
        return iter(self.tfs)

    def __repr__(self) -> str:
        body = ", ".join("[" + ", ".join(repr(g) for g in r) + "]" for r in self._tfs)
        return f"FOTFMatrix([{body}], inputs={self.input_labels!r}, outputs={self.output_labels!r})"

    def _index(self, key: Any, labels: list[str], what: str) -> list[int]:
        n = len(labels)
        if isinstance(key, slice):
            return list(range(n))[key]
        if isinstance(key, str):
            if key not in labels:
                raise KeyError(f"no {what} named {key!r}; {what}s are {labels}")
            return [labels.index(key)]
        if isinstance(key, (int, np.integer)) and not isinstance(key, bool):
            k = int(key)
            if not -n <= k < n:
                raise IndexError(f"{what} index {k} out of range for {n} {what}s")
            return [k % n]
        if isinstance(key, (list, tuple)):
            return [i for x in key for i in self._index(x, labels, what)]
        raise TypeError(f"{what} index must be an int, a name, a slice or a list, got {key!r}")

    def __getitem__(self, key: Any) -> Any:
        if not (isinstance(key, tuple) and len(key) == 2):
            raise TypeError("index a transfer matrix as G[output, input] (names or positions)")
        ko, ki = key
        rows = self._index(ko, self.output_labels, "output")
        cols = self._index(ki, self.input_labels, "input")
        scalar = not isinstance(ko, (slice, list, tuple)) and not isinstance(
            ki, (slice, list, tuple)
        )
        if scalar:
            return self._tfs[rows[0]][cols[0]]
        return FOTFMatrix(
            [[self._tfs[i][j] for j in cols] for i in rows],
            inputs=[self.input_labels[j] for j in cols],
            outputs=[self.output_labels[i] for i in rows],
        )

    def __call__(self, s: ArrayLike | complex) -> ComplexArray:
        """Evaluate G(s).

        Parameters
        ----------
        s : complex or array_like of complex
            Points on the principal sheet.

        Returns
        -------
        numpy.ndarray of complex
            Shape ``s.shape + (p, m)``.

        References
        ----------
        Book §3.1, eq. (3.7).
        """
        z = as_complex_array("s", s, ndim=None) + 0j
        out = np.empty((*z.shape, *self.shape), dtype=complex)
        for i, r in enumerate(self._tfs):
            for j, g in enumerate(r):
                out[..., i, j] = g(z)
        return out

    # ----------------------------------------------------------- algebra
    @staticmethod
    def _coerce(x: Any) -> FOTFMatrix:
        if isinstance(x, FOTFMatrix):
            return x
        return FOTFMatrix(x)

    def _same_shape(self, other: FOTFMatrix, op: str) -> None:
        if self.shape != other.shape:
            raise ValueError(
                f"cannot {op} transfer matrices of shapes {self.shape} and {other.shape}"
            )

    def __add__(self, other: Any) -> FOTFMatrix:
        o = self._coerce(other)
        self._same_shape(o, "add")
        return FOTFMatrix(
            [
                [a + b for a, b in zip(ra, rb, strict=True)]
                for ra, rb in zip(self._tfs, o._tfs, strict=True)
            ],
            inputs=self.input_labels,
            outputs=self.output_labels,
        )

    def __radd__(self, other: Any) -> FOTFMatrix:
        return self._coerce(other) + self

    def __neg__(self) -> FOTFMatrix:
        return FOTFMatrix(
            [[-g for g in r] for r in self._tfs],
            inputs=self.input_labels,
            outputs=self.output_labels,
        )

    def __sub__(self, other: Any) -> FOTFMatrix:
        return self + (-self._coerce(other))

    def __rsub__(self, other: Any) -> FOTFMatrix:
        return self._coerce(other) + (-self)

    def __mul__(self, other: Any) -> FOTFMatrix:
        o = self._coerce(other)
        if o.issiso() and not self.issiso():
            k = o._tfs[0][0]
            return FOTFMatrix(
                [[g * k for g in r] for r in self._tfs],
                inputs=self.input_labels,
                outputs=self.output_labels,
            )
        if self.issiso() and not o.issiso():
            return o.__rmul__(self)
        if self.ninputs != o.noutputs:
            raise ValueError(
                f"cannot multiply a {self.shape} by a {o.shape} transfer matrix "
                "(inputs of the left must equal outputs of the right)"
            )
        return FOTFMatrix(
            _matmul(self._tfs, o._tfs), inputs=o.input_labels, outputs=self.output_labels
        )

    def __rmul__(self, other: Any) -> FOTFMatrix:
        o = self._coerce(other)
        if o.issiso():
            k = o._tfs[0][0]
            return FOTFMatrix(
                [[k * g for g in r] for r in self._tfs],
                inputs=self.input_labels,
                outputs=self.output_labels,
            )
        return o * self

    def feedback(self, other: Any = 1, sign: int = -1) -> FOTFMatrix:
        """Closed loop (I - sign G K)^-1 G.

        Parameters
        ----------
        other : FOTFMatrix or entry-like, default 1
            Feedback path K (m x p; a scalar or SISO entry is K = k I).
        sign : {-1, 1}, default -1
            -1 for negative feedback.

        Returns
        -------
        FOTFMatrix
            The closed loop from the inputs of G to its outputs.

        Raises
        ------
        ValueError
            If the shapes do not fit or ``sign`` is not +-1.
        ZeroDivisionError
            If det(I - sign G K) vanishes identically.

        Notes
        -----
        The inverse is Gauss-Jordan elimination with entry arithmetic
        (exact, no cancellation), limited to p <= 8; O(p^3) entry products.
        For commensurate delay-free loops the loop is also closed on the
        stacked state-space realization (Kalman-reduced, converted back
        entry by entry: minimal common denominators), and the form that
        evaluates closer to (I - sign G K)^-1 G at five test points is
        returned (the state-space form keeps ~12 digits near lightly damped
        integer-order poles where expanded products keep ~9).

        References
        ----------
        Book §13.2.2 (``feedback`` of MIMO objects); python-control
        ``feedback`` convention.
        """
        if sign not in (-1, 1):
            raise ValueError(f"sign must be -1 or 1, got {sign!r}")
        p, m = self.shape
        if isinstance(other, FOTFMatrix):
            K = other
        else:
            k = _entry(other, "other")
            K = FOTFMatrix([[k if i == j else FOTF(0.0) for j in range(p)] for i in range(m)])
        if K.shape != (m, p):
            raise ValueError(f"the feedback path must be {m} x {p}, got {K.shape}")
        GK = _matmul(self._tfs, K._tfs)
        M = [
            [(FOTF(1.0) if i == j else FOTF(0.0)) - sign * GK[i][j] for j in range(p)]
            for i in range(p)
        ]
        exact = FOTFMatrix(
            _matmul(_inverse(M), self._tfs), inputs=self.input_labels, outputs=self.output_labels
        )
        cl = _ss_feedback(self, K, sign)
        if cl is None:
            return exact
        ss_form = FOTFMatrix(cl, inputs=self.input_labels, outputs=self.output_labels)
        # keep the form that evaluates closer to the loop at a few points
        z = np.array([0.37j, 1.3 + 0.9j, 4.1j, 0.05 + 0.02j, 30.0j])
        Gz, Kz = self(z), K(z)
        with np.errstate(all="ignore"):
            ref = np.linalg.solve(np.eye(p) - sign * Gz @ Kz, Gz)
            e_ss = float(np.max(np.abs(ss_form(z) - ref) / np.maximum(np.abs(ref), 1e-300)))
            e_ex = float(np.max(np.abs(exact(z) - ref) / np.maximum(np.abs(ref), 1e-300)))
        return ss_form if e_ss < e_ex else exact

    # ------------------------------------------------------- conversions
    def commensurate_base(self) -> float | None:
        """Common base order q of all entries (None if there is none).

        Returns
        -------
        float or None
            The largest q with every order an integer multiple of q.

        References
        ----------
        Book §2.3.1, eq. (2.50).
        """
        orders = [o for r in self._tfs for g in r for o in (*g.num.orders, *g.den.orders)]
        q, _ = commensurate_base(np.asarray(orders, dtype=float) if orders else np.zeros(0))
        return q

    def to_foss(self, minimal: bool = True) -> FOSS:
        """Commensurate state-space realization of the whole matrix.

        Parameters
        ----------
        minimal : bool, default True
            Remove uncontrollable and unobservable states (orthogonal
            Kalman decomposition).

        Returns
        -------
        FOSS
            D^alpha x = A x + B u, y = C x + D u with alpha = q (q > 1
            replaced by q/ceil(q)).

        Raises
        ------
        ValueError
            If an entry has a delay, the orders have no common base, or an
            entry is improper in lambda.

        Notes
        -----
        Each entry is realized in controllable companion form (Book eqs.
        (3.13)-(3.15)) in the common lambda = s^q and the blocks are stacked
        (n = sum of the entry degrees); the Kalman reduction uses the ranks
        of the controllability/observability matrices (SVD, tolerance
        1e-10 relative). Cost O(n^3).

        References
        ----------
        Book §3.1.2, eqs. (3.12)-(3.15); Book §3.2 (controllability and
        observability).
        """
        q = self.commensurate_base()
        if q is None:
            raise ValueError("the entries have no common base order; no FOSS realization exists")
        if any(g.delay or g.has_loop_delay() for r in self._tfs for g in r):
            raise ValueError("a state-space realization cannot hold delays")
        if q > 1 + ORDER_TOL:
            q = q / math.ceil(q - ORDER_TOL)
        p, m = self.shape
        blocks = []
        for i, r in enumerate(self._tfs):
            for j, g in enumerate(r):
                b = lambda_polynomial(g.num, q) if not g.num.is_zero() else np.zeros(1)
                a = lambda_polynomial(g.den, q)
                if b.size > a.size:
                    raise ValueError(f"entry [{i}][{j}] is improper in lambda = s^{q:g}: {g!r}")
                blocks.append((i, j, _companion(b, a, q)))
        n = sum(s.nstates for *_ij, s in blocks)
        A = np.zeros((n, n))
        B = np.zeros((n, m))
        C = np.zeros((p, n))
        D = np.zeros((p, m))
        k = 0
        for i, j, s in blocks:
            ns = s.nstates
            A[k : k + ns, k : k + ns] = s.A
            B[k : k + ns, j] = s.B[:, 0]
            C[i, k : k + ns] = s.C[0]
            D[i, j] = s.D[0, 0]
            k += ns
        if minimal and n:
            A, B, C = _kalman_minimal(A, B, C)
        return FOSS(A, B, C, D, q)

    def to_control(
        self, method: str = "oustaloup", wb: float = 1e-3, wh: float = 1e3, N: int = 5
    ) -> Any:
        """python-control transfer matrix: exact for integer orders, approximated otherwise.

        Parameters
        ----------
        method : str, default "oustaloup"
            Approximation of fractional entries (see
            :func:`focontrol.approximate`); integer-order entries are exact.
        wb, wh : float, default 1e-3, 1e3
            Band of the approximation, rad/s.
        N : int, default 5
            Order of the approximation.

        Returns
        -------
        control.TransferFunction
            MIMO transfer function with the same signal names.

        Raises
        ------
        ValueError
            If an entry has a delay and cannot be approximated.

        Notes
        -----
        Entry by entry; cost of one SISO approximation per fractional entry.

        References
        ----------
        Book §13.2 (``fotf2sl``-style integer models); python-control 0.10
        ``TransferFunction``.
        """
        import control

        from ..approx import approximate  # lazy: approx is above lti

        nums: list[list[list[float]]] = []
        dens: list[list[list[float]]] = []
        for r in self._tfs:
            nr, dr = [], []
            for g in r:
                t = (
                    g.to_control()
                    if g.is_integer_order() and not g.delay
                    else approximate(g, method, wb, wh, N)
                )
                nr.append(list(np.asarray(t.num[0][0], dtype=float)))
                dr.append(list(np.asarray(t.den[0][0], dtype=float)))
            nums.append(nr)
            dens.append(dr)
        return control.TransferFunction(
            nums, dens, inputs=self.input_labels, outputs=self.output_labels, name=self.name
        )

    @classmethod
    def from_control(cls, sys: Any) -> FOTFMatrix:
        """Transfer matrix of a continuous-time python-control system.

        Parameters
        ----------
        sys : control.TransferFunction or control.StateSpace
            Continuous-time LTI system (signal names are kept).

        Returns
        -------
        FOTFMatrix
            Integer-order entries.

        Raises
        ------
        TypeError
            If ``sys`` is not a python-control LTI system.

        References
        ----------
        python-control 0.10 ``TransferFunction``/``StateSpace``.
        """
        import control

        if isinstance(sys, control.StateSpace):
            m = FOSS(sys.A, sys.B, sys.C, sys.D, 1.0)
            return cls(m, inputs=sys.input_labels, outputs=sys.output_labels)
        if not isinstance(sys, control.TransferFunction):
            raise TypeError(f"sys must be a control.TransferFunction or StateSpace, got {sys!r}")
        rows = [
            [FOTF(sys.num[i][j], None, sys.den[i][j]) for j in range(sys.ninputs)]
            for i in range(sys.noutputs)
        ]
        return cls(rows, inputs=sys.input_labels, outputs=sys.output_labels)

    # ---------------------------------------------------------- analysis
    def frequency_response(self, omega: ArrayLike) -> Any:
        """MIMO frequency response as a python-control FRD.

        Parameters
        ----------
        omega : array_like of float
            Frequencies in rad/s, > 0.

        Returns
        -------
        control.FrequencyResponseData
            Data of shape (p, m, len(omega)) with the signal names.

        Raises
        ------
        ValueError
            If a frequency is not finite and > 0.

        References
        ----------
        Book §2.3.3.2 (frequency response); python-control 0.10 ``FRD``.
        """
        import control

        from .._validation import as_float_array

        w = as_float_array("omega", omega)
        if np.any(w <= 0):
            raise ValueError(f"omega must be > 0, got {float(np.min(w)):g}")
        H = np.moveaxis(self(1j * w), 0, -1)
        return control.FRD(
            H, w, inputs=self.input_labels, outputs=self.output_labels, name=self.name
        )

    def singular_values(self, omega: ArrayLike) -> FloatArray:
        """Singular values of G(j omega), descending.

        Parameters
        ----------
        omega : array_like of float
            Frequencies in rad/s, > 0.

        Returns
        -------
        numpy.ndarray
            Shape (min(p, m), len(omega)) (python-control's
            ``singular_values_response`` layout).

        References
        ----------
        Book §13.2.5 (``sigma``); python-control 0.10
        ``singular_values_response``.
        """
        from .._validation import as_float_array

        w = as_float_array("omega", omega)
        if np.any(w <= 0):
            raise ValueError(f"omega must be > 0, got {float(np.min(w)):g}")
        sv = np.linalg.svd(self(1j * w), compute_uv=False)
        return np.asarray(sv.T, dtype=float)

    def poles(self) -> ComplexArray:
        """Poles: McMillan poles (commensurate) or the poles of the entries.

        Returns
        -------
        numpy.ndarray of complex
            For commensurate delay-free matrices whose realization has at
            most 400 states, the principal-sheet images of the eigenvalues
            of the minimal realization (:meth:`to_foss`); otherwise the
            distinct poles of all entries (:meth:`FOTF.poles`).

        Raises
        ------
        ValueError
            If an entry has a loop delay.

        Notes
        -----
        Minimal realization O(n^3) or one principal-sheet root search per
        entry.

        References
        ----------
        Book §3.1.1, eq. (3.9); Book §2.3.2.1.
        """
        m = self._realization()
        if m is not None:
            return m.poles()
        out: list[complex] = []
        for r in self._tfs:
            for g in r:
                for z in g.poles():
                    if all(abs(z - u) > 1e-9 * max(1.0, abs(u)) for u in out):
                        out.append(complex(z))
        arr = np.asarray(out, dtype=complex)
        return arr[np.lexsort((arr.imag, arr.real))] if arr.size else arr

    def _realization(self) -> FOSS | None:
        q = self.commensurate_base()
        if q is None or any(g.delay or g.has_loop_delay() for r in self._tfs for g in r):
            return None
        qq = q / math.ceil(q - ORDER_TOL) if q > 1 + ORDER_TOL else q
        n = sum(round(g.den.degree / qq) for r in self._tfs for g in r)
        if n > 400:
            return None
        try:
            return self.to_foss()
        except ValueError:
            return None

    def zeros(self) -> ComplexArray:
        """Transmission zeros of a square commensurate transfer matrix.

        Returns
        -------
        numpy.ndarray of complex
            Principal-sheet images s of the finite generalized eigenvalues
            lambda of the Rosenbrock pencil [[A - lambda I, B], [C, D]] of
            the minimal realization.

        Raises
        ------
        ValueError
            If the matrix is not square, not commensurate, has delays, or
            its realization is too large (> 400 states).

        Notes
        -----
        ``scipy.linalg.eigvals`` on the (n + m) pencil, O((n + m)^3).

        References
        ----------
        Book §3.1 (FO state space); Rosenbrock system matrix, e.g.
        Skogestad and Postlethwaite, Multivariable Feedback Control, 2nd
        ed., §4.5.
        """
        from scipy.linalg import eigvals

        if self.issiso():
            return self._tfs[0][0].zeros()
        p, m = self.shape
        if p != m:
            raise ValueError(f"transmission zeros need a square matrix, got {p} x {m}")
        f = self._realization()
        if f is None:
            raise ValueError(
                "transmission zeros need a commensurate, delay-free matrix with a "
                "realization of at most 400 states"
            )
        n = f.nstates
        P = np.block([[f.A, f.B], [f.C, f.D]])
        Q = np.zeros_like(P)
        Q[:n, :n] = np.eye(n)
        with np.errstate(all="ignore"):
            lam = eigvals(P, Q)
        lam = lam[np.isfinite(lam) & (np.abs(lam) < 1e12)]
        integer = abs(f.alpha - round(f.alpha)) <= ORDER_TOL
        return principal_sheet_roots(lam, f.alpha, integer=integer)

    def stability(self) -> StabilityReport:
        """BIBO stability: every entry stable.

        Returns
        -------
        StabilityReport
            ``stable`` iff all entries are stable, ``marginal`` if none is
            unstable and one is marginal; ``poles`` all entry poles found,
            ``method`` the SISO routes used, ``message`` names the entries
            that are not stable.

        Notes
        -----
        A transfer matrix is BIBO stable iff each entry is (Book §3.1.1);
        one :func:`focontrol.stability` per entry.

        References
        ----------
        Book §2.3.2.2, eq. (2.62); Book §3.1.1, eq. (3.10).
        """
        from ..analysis import StabilityReport, stability

        reps = [[stability(g) for g in r] for r in self._tfs]
        flat = [(i, j, rp) for i, r in enumerate(reps) for j, rp in enumerate(r)]
        bad = [
            f"{self.output_labels[i]} <- {self.input_labels[j]}: {rp.message}"
            for i, j, rp in flat
            if not rp.stable
        ]
        stable = not bad
        n_unst = max((rp.n_unstable for *_ij, rp in flat), default=0)
        marginal = not stable and all(rp.stable or rp.marginal for *_ij, rp in flat)
        methods = sorted({rp.method for *_ij, rp in flat})
        poles = np.concatenate([rp.poles for *_ij, rp in flat])
        msg = (
            f"stable: all {len(flat)} entries are BIBO stable"
            if stable
            else ("marginally stable" if marginal else "unstable") + ": " + "; ".join(bad)
        )
        return StabilityReport(
            stable,
            marginal,
            "+".join(methods),
            None,
            np.zeros(0, complex),
            poles,
            n_unst,
            None,
            msg,
        )

    def is_stable(self) -> bool:
        """Return True if every entry is BIBO stable.

        Returns
        -------
        bool
            ``self.stability().stable``.

        References
        ----------
        Book §3.1.1, eq. (3.10).
        """
        return bool(self.stability().stable)

    def h2norm(self) -> float:
        """H2 norm sqrt(sum_ij ||G_ij||_2^2).

        Returns
        -------
        float
            The Frobenius-H2 norm; inf if an entry has an infinite norm.

        Notes
        -----
        ||G||_2^2 = (1/2 pi) int trace(G^H G) d omega is the sum of the entry
        norms squared; one :func:`focontrol.h2norm` per non-zero entry.

        References
        ----------
        Book §13.2.5 (``norm``); Skogestad and Postlethwaite (2005), §4.10.1.
        """
        from ..analysis import h2norm

        tot = 0.0
        for r in self._tfs:
            for g in r:
                if not g.is_zero():
                    tot += h2norm(g) ** 2
        return math.sqrt(tot)

    def hinfnorm(self) -> tuple[float, float]:
        """H-infinity norm sup_omega sigma_max(G(j omega)) by a global search.

        Returns
        -------
        value : float
            The norm (inf for an unstable or improper matrix).
        omega_peak : float
            Frequency of the peak, rad/s (inf if the supremum is at
            omega -> inf, 0.0 at DC).

        Notes
        -----
        Unstable entries give inf (as the SISO norm). Otherwise sigma_max
        is sampled on 200 points per decade over the union of the entries'
        analysis ranges and every local maximum is refined by bounded
        scalar maximization in ln omega (xatol 1e-12): accurate to about
        1e-12 relative for peaks resolved by the grid.

        References
        ----------
        Book §13.2.5 (``norm(G, inf)``); Skogestad and Postlethwaite
        (2005), §4.10.2.
        """
        from scipy.optimize import minimize_scalar

        from ..analysis import stability
        from ..analysis.frequency import _analysis_range

        for r in self._tfs:
            for g in r:
                if not g.is_zero() and (g.relative_order() < -ORDER_TOL or not stability(g).stable):
                    return math.inf, math.inf
        los, his = [], []
        for r in self._tfs:
            for g in r:
                if not g.is_zero():
                    lo, hi = _analysis_range(g)
                    los.append(lo)
                    his.append(hi)
        if not los:
            return 0.0, 0.0
        lo, hi = min(los), max(his)
        x = np.linspace(math.log(lo), math.log(hi), int(200 * math.log10(hi / lo)) + 3)

        def smax(xv: FloatArray) -> FloatArray:
            sv = np.linalg.svd(self(1j * np.exp(xv)), compute_uv=False)
            return np.asarray(sv[..., 0], dtype=float)

        v = smax(x)
        cand = [int(np.argmax(v))]
        cand += list(np.flatnonzero((v[1:-1] >= v[:-2]) & (v[1:-1] >= v[2:])) + 1)
        best, wbest = float(v[cand[0]]), float(math.exp(x[cand[0]]))
        for i in set(cand):
            a, b = x[max(i - 1, 0)], x[min(i + 1, x.size - 1)]
            if b <= a:
                continue
            res = minimize_scalar(
                lambda t: -float(smax(np.array([t]))[0]),
                bounds=(a, b),
                method="bounded",
                options={"xatol": 1e-12},
            )
            if -res.fun > best:
                best, wbest = float(-res.fun), float(math.exp(res.x))
        dc = np.array([[g.dcgain() for g in r] for r in self._tfs])
        if np.all(np.isfinite(dc)):
            s0 = float(np.linalg.svd(dc, compute_uv=False)[0])
            if s0 > best * (1 + 1e-12):
                best, wbest = s0, 0.0
        return best, wbest

    def _relabel(self, resp: Any) -> Any:
        resp.output_labels = list(self.output_labels)
        if (
            getattr(resp, "input_labels", None) is not None
            and len(resp.input_labels) == self.ninputs
        ):
            resp.input_labels = list(self.input_labels)
        if (
            getattr(resp, "trace_labels", None) is not None
            and len(resp.trace_labels) == self.ninputs
        ):
            resp.trace_labels = [f"From {nm}" for nm in self.input_labels]
        return resp

    def step_response(
        self, timepts: Any = None, *, method: str = "auto", order: int | None = None
    ) -> Any:
        """Step responses of every channel with the fast engine.

        Parameters
        ----------
        timepts : array_like or float, optional
            Times (uniform grid) or the final time; default from the poles.
        method : {"auto", "gl", "exact"}, default "auto"
            As :func:`focontrol.step_response`.
        order : int, optional
            Lubich order of the GL engine; default as :func:`focontrol.step_response`
            (3 with the accuracy-controlled "auto", 2 with "gl").

        Returns
        -------
        control.TimeResponseData
            outputs x inputs x time traces with the signal names.

        References
        ----------
        Book §2.4 and §13.2.4 (``step``); python-control 0.10
        ``step_response``.
        """
        from ..analysis import step_response

        return self._relabel(step_response(self, timepts, method=method, order=order))

    def impulse_response(
        self, timepts: Any = None, *, method: str = "auto", order: int | None = None
    ) -> Any:
        """Impulse responses of every channel with the fast engine.

        Parameters
        ----------
        timepts : array_like or float, optional
            Times or the final time.
        method : {"auto", "gl", "exact"}, default "auto"
            As :func:`focontrol.impulse_response`.
        order : int, optional
            Lubich order of the GL engine; default as :func:`focontrol.step_response`
            (3 with the accuracy-controlled "auto", 2 with "gl").

        Returns
        -------
        control.TimeResponseData
            outputs x inputs x time traces with the signal names.

        References
        ----------
        Book §2.4, §13.2.4 (``impulse``); python-control 0.10.
        """
        from ..analysis import impulse_response

        return self._relabel(impulse_response(self, timepts, method=method, order=order))

    def forced_response(self, timepts: Any, inputs: Any, *, order: int | None = None) -> Any:
        """Response to the inputs u(t) (one row per input).

        Parameters
        ----------
        timepts : array_like
            Uniform time grid.
        inputs : array_like
            Shape (m, len(timepts)) (or (len(timepts),) for one input).
        order : int, optional
            Lubich order of the GL engine; by default the choice of
            :func:`focontrol.forced_response` (exact where reliable, else
            GL of order 2).

        Returns
        -------
        control.TimeResponseData
            outputs x time with the signal names.

        References
        ----------
        Book §2.4, §13.2.4 (``lsim``); python-control 0.10.
        """
        from ..analysis import forced_response

        return self._relabel(forced_response(self, timepts, inputs, order=order))


def append(*systems: FOTFMatrix) -> FOTFMatrix:
    """Block-diagonal stacking of transfer matrices (python-control ``append``).

    Parameters
    ----------
    *systems : FOTFMatrix or entry-like
        Systems; inputs and outputs are concatenated.

    Returns
    -------
    FOTFMatrix
        diag(G1, G2, ...); names kept when they stay unique, else defaults.

    Raises
    ------
    ValueError
        If no system is given.

    References
    ----------
    python-control 0.10 ``append``; Book §13.2.2.
    """
    if not systems:
        raise ValueError("append needs at least one system")
    mats = [FOTFMatrix._coerce(s) for s in systems]
    p = sum(g.noutputs for g in mats)
    m = sum(g.ninputs for g in mats)
    rows = [[FOTF(0.0)] * m for _ in range(p)]
    r0 = c0 = 0
    for g in mats:
        for i in range(g.noutputs):
            for j in range(g.ninputs):
                rows[r0 + i][c0 + j] = g._tfs[i][j]
        r0 += g.noutputs
        c0 += g.ninputs
    ins = [n for g in mats for n in g.input_labels]
    outs = [n for g in mats for n in g.output_labels]
    return FOTFMatrix(
        rows,
        inputs=ins if len(set(ins)) == m else None,
        outputs=outs if len(set(outs)) == p else None,
    )


def mimo_series(*systems: FOTFMatrix) -> FOTFMatrix:
    """Series connection: the output of each system drives the next.

    Parameters
    ----------
    *systems : FOTFMatrix or entry-like
        G1, G2, ...; the result is ... G2 G1. A SISO (1 x 1) system in the
        chain acts on every channel, as a scalar gain would (the rule of
        ``*``, as in python-control 0.10).

    Returns
    -------
    FOTFMatrix
        From the inputs of G1 to the outputs of the last.

    Raises
    ------
    ValueError
        If no system is given or the sizes of two MIMO neighbours do not chain.

    References
    ----------
    python-control 0.10 ``series``; Book §13.2.2.
    """
    if not systems:
        raise ValueError("series needs at least one system")
    out = FOTFMatrix._coerce(systems[0])
    for s in systems[1:]:
        out = FOTFMatrix._coerce(s) * out
    return out


def mimo_parallel(*systems: FOTFMatrix) -> FOTFMatrix:
    """Parallel connection: the sum of the systems.

    Parameters
    ----------
    *systems : FOTFMatrix or entry-like
        Systems of equal shape.

    Returns
    -------
    FOTFMatrix
        G1 + G2 + ...

    Raises
    ------
    ValueError
        If no system is given or the shapes differ.

    References
    ----------
    python-control 0.10 ``parallel``; Book §13.2.2.
    """
    if not systems:
        raise ValueError("parallel needs at least one system")
    out = FOTFMatrix._coerce(systems[0])
    for s in systems[1:]:
        out = out + FOTFMatrix._coerce(s)
    return out


def _ss_feedback(G: FOTFMatrix, K: FOTFMatrix, sign: int) -> FOSS | None:
    """Closed loop on the stacked commensurate realization (None if not realizable).

    With P = diag(G, K) = (A, B, C, D), u = E r + F y (u_G = r + sign y_K,
    u_K = y_G) and M = (I - F D)^-1: A + B M F C, B M E, C + D M F C, D M E,
    then the Kalman reduction. The transfer matrix of the result has the
    minimal common denominators (fewer digits lost than the entry products).
    """
    p, m = G.shape
    P = append(G, K)
    if P._realization() is None:
        return None
    try:
        f = P.to_foss(minimal=False)
    except ValueError:
        return None
    A, B, C, D = f.A, f.B, f.C, f.D
    nu, ny = m + p, p + m
    E = np.zeros((nu, m))
    E[:m, :m] = np.eye(m)
    F = np.zeros((nu, ny))
    F[:m, p:] = sign * np.eye(m)
    F[m:, :p] = np.eye(p)
    Mi = np.eye(nu) - F @ D
    if np.linalg.cond(Mi) > 1e12:
        return None
    M = np.linalg.solve(Mi, np.hstack([F @ C, E]))
    MFC, ME = M[:, : A.shape[0]], M[:, A.shape[0] :]
    Acl, Bcl = A + B @ MFC, B @ ME
    Ccl, Dcl = (C + D @ MFC)[:p], (D @ ME)[:p]
    if Acl.shape[0]:
        Acl, Bcl, Ccl = _kalman_minimal(Acl, Bcl, Ccl)
    return FOSS(Acl, Bcl, Ccl, Dcl, f.alpha)


def _matmul(X: Sequence[Sequence[FOTF]], Y: Sequence[Sequence[FOTF]]) -> list[list[FOTF]]:
    p, k, m = len(X), len(Y), len(Y[0])
    out: list[list[FOTF]] = []
    for i in range(p):
        row = []
        for j in range(m):
            acc = FOTF(0.0)
            for t in range(k):
                if not (X[i][t].is_zero() or Y[t][j].is_zero()):
                    acc = acc + X[i][t] * Y[t][j]
            row.append(acc.simplify())
        out.append(row)
    return out


def _inverse(M: list[list[FOTF]]) -> list[list[FOTF]]:
    """Gauss-Jordan inverse with entry arithmetic (first structurally non-zero pivot)."""
    n = len(M)
    if n > _MAX_INVERT:
        raise ValueError(f"a loop of {n} signals is too large: at most {_MAX_INVERT}")
    one, zero = FOTF(1.0), FOTF(0.0)
    W = [list(r) + [one if i == j else zero for j in range(n)] for i, r in enumerate(M)]
    for c in range(n):
        piv = next((r for r in range(c, n) if not W[r][c].is_zero()), None)
        if piv is None:
            raise ZeroDivisionError("the loop matrix is singular: the loop is not well posed")
        W[c], W[piv] = W[piv], W[c]
        pv = W[c][c]
        W[c] = [x if x.is_zero() else (x / pv).simplify() for x in W[c]]
        for r in range(n):
            f = W[r][c]
            if r != c and not f.is_zero():
                W[r] = [
                    x if y.is_zero() else (x - f * y).simplify()
                    for x, y in zip(W[r], W[c], strict=True)
                ]
    return [r[n:] for r in W]


def _kalman_minimal(
    A: FloatArray, B: FloatArray, C: FloatArray, rtol: float = 1e-10
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Controllable, then observable part (orthonormal bases of the Krylov spaces)."""

    def basis(M: FloatArray) -> FloatArray:
        if M.size == 0:
            return np.zeros((M.shape[0], 0))
        U, sv, _ = np.linalg.svd(M, full_matrices=False)
        r = int(np.sum(sv > rtol * max(float(sv[0]), 1e-300))) if sv.size else 0
        return U[:, :r]

    def krylov(A: FloatArray, B: FloatArray) -> FloatArray:
        n = A.shape[0]
        cols = [B]
        V = basis(B)
        for _ in range(n):
            W = A @ V
            V2 = basis(np.hstack([V, W]))
            if V2.shape[1] == V.shape[1]:
                break
            V = V2
        del cols
        return V

    V = krylov(A, B)
    A, B, C = V.T @ A @ V, V.T @ B, C @ V
    W = krylov(A.T, C.T)
    return W.T @ A @ W, W.T @ B, C @ W


def mimo_interconnect(
    syslist: Sequence[FOTFMatrix],
    inplist: Sequence[str],
    outlist: Sequence[str],
    *,
    name: str | None = None,
) -> FOTFMatrix:
    """Connect transfer matrices by signal names (python-control's implicit interconnect).

    Parameters
    ----------
    syslist : sequence of FOTFMatrix
        Subsystems; an input of one is connected to the output of another
        with the same name. A summing junction is a constant matrix, e.g.
        ``FOTFMatrix([[1, -1]], inputs=["r", "y"], outputs=["e"])``.
    inplist : sequence of str
        External inputs: names of subsystem inputs not driven by an output.
    outlist : sequence of str
        Outputs of the result: names of subsystem outputs.
    name : str, optional
        Name of the result.

    Returns
    -------
    FOTFMatrix
        From ``inplist`` to ``outlist``.

    Raises
    ------
    ValueError
        If an output name is used twice, a subsystem input is neither
        driven nor external, or a name in ``outlist`` is unknown.

    Notes
    -----
    With all subsystems stacked, y = G u and u = E r + F y, so
    y = (I - G F)^-1 G E r. Exact entry arithmetic; the loop matrix is
    inverted by Gauss-Jordan elimination (at most 8 outputs in all).

    References
    ----------
    python-control 0.10 ``interconnect`` (implicit connections by signal
    name); Book §13.2.2.
    """
    if not syslist or not all(isinstance(s, FOTFMatrix) for s in syslist):
        raise TypeError("syslist must be a non-empty sequence of FOTFMatrix")
    outs: list[str] = []
    ins: list[str] = []
    for s in syslist:
        outs += s.output_labels
        ins += s.input_labels
    if len(set(outs)) != len(outs):
        raise ValueError(f"output names must be unique across syslist, got {outs}")
    inplist = list(inplist)
    outlist = list(outlist)
    for nm in outlist:
        if nm not in outs:
            raise ValueError(f"outlist name {nm!r} is not an output of syslist ({outs})")
    for nm in ins:
        if nm not in outs and nm not in inplist:
            raise ValueError(f"input {nm!r} is neither an output of syslist nor in inplist")
    n_y, n_u = len(outs), len(ins)
    zero = FOTF(0.0)
    G = [[zero] * n_u for _ in range(n_y)]
    r0 = c0 = 0
    for s in syslist:
        for i in range(s.noutputs):
            for j in range(s.ninputs):
                G[r0 + i][c0 + j] = s._tfs[i][j]
        r0 += s.noutputs
        c0 += s.ninputs
    # u = E r + F y
    E = [
        [
            FOTF(1.0) if ins[a] == inplist[b] and ins[a] not in outs else zero
            for b in range(len(inplist))
        ]
        for a in range(n_u)
    ]
    F = [[FOTF(1.0) if ins[a] == outs[b] else zero for b in range(n_y)] for a in range(n_u)]
    GF = _matmul(G, F)
    M = [[(FOTF(1.0) if i == j else zero) - GF[i][j] for j in range(n_y)] for i in range(n_y)]
    sel = [outs.index(nm) for nm in outlist]
    looped = any(not GF[i][j].is_zero() for i in range(n_y) for j in range(n_y))
    Minv = _inverse(M) if looped else M
    T = _matmul(_matmul(Minv, G), E)
    return FOTFMatrix([T[i] for i in sel], inputs=inplist, outputs=outlist, name=name)
