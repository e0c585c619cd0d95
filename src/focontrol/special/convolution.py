"""Causal convolution and lower-triangular Toeplitz solves: the shared kernels.

Every Grünwald–Letnikov / Lubich convolution sum in focontrol goes through
:func:`causal_convolve`, and every implicit linear GL/Lubich scheme (a
lower-triangular Toeplitz system) goes through :func:`toeplitz_lower_solve`
(one numerical engine per concern). Book §2.2.2, eqs. (2.35),
(2.42)–(2.45) give the sums these kernels evaluate.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import scipy.fft as sfft
import scipy.linalg as sla

from .._errors import NumericalError
from .._validation import check_int

__all__ = [
    "causal_convolve",
    "series_inverse",
    "toeplitz_lower_solve",
]

_EPS = float(np.finfo(np.float64).eps)
#: Below this many multiply-adds (shorter length * n) the direct sum is used.
_DIRECT_WORK = 1 << 16
#: A kernel (or signal) at most this long is always convolved directly.
_DIRECT_TAPS = 48
#: In the FFT path the first taps of the kernel are summed directly (see Notes).
_HEAD_TAPS = 32
#: Minimum block length of the overlap-add path (short kernels).
_OA_BLOCK = 8192
#: Leaf length target of the Toeplitz solve: leaves have between _LEAF / 2 and _LEAF samples.
_LEAF = 4096
#: Toeplitz systems of at most this many rows are solved by forward substitution.
_FILTER_MAX = 256
#: Largest accepted ||c_B * g_B - e_0||_1 + eps ||c_B||_1 ||g_B||_2 sqrt(B) of a leaf
#: (its relative residual); above it the reference divide and conquer is used.
_LEAF_RESIDUAL = 2e-12
#: Leaf size of the reference divide and conquer (dense triangular inverse).
_DC_LEAF = 128
#: Reference D&C: updates of blocks up to this length are dense, longer ones FFT.
_DENSE_UPDATE = 512


def _as_numeric(name: str, x: Any) -> Any:
    """``np.asarray(x)`` after checking that the values are numbers."""
    arr = np.asarray(x)
    if arr.dtype == object or arr.dtype.kind not in "biufc":
        raise TypeError(f"{name} must be numeric, got array of dtype {arr.dtype}")
    return arr


def _fft_convolve(a: Any, b: Any, n: int) -> Any:
    """First ``n`` samples of the linear convolution of a (1-D) and b (..., m) by FFT."""
    la, lb = a.shape[-1], b.shape[-1]
    full = la + lb - 1
    if np.iscomplexobj(a) or np.iscomplexobj(b):
        size = sfft.next_fast_len(full, real=False)
        fa = sfft.fft(a, size)
        fb = sfft.fft(b, size, axis=-1)
        out = sfft.ifft(fa * fb, size, axis=-1)
    else:
        size = sfft.next_fast_len(full, real=True)
        fa = sfft.rfft(a, size)
        fb = sfft.rfft(b, size, axis=-1)
        out = sfft.irfft(fa * fb, size, axis=-1)
    return out[..., :n]


def _direct_convolve(a: Any, b: Any, n: int, out: Any) -> None:
    """Direct causal convolution into ``out`` (shape (..., n)); a is 1-D."""
    la, lb = a.shape[0], b.shape[-1]
    if b.ndim == 1:
        full = np.convolve(a, b)
        m = min(n, full.shape[0])
        out[:m] = full[:m]
        return
    # Batched: loop over the taps of the shorter sequence, vectorized over rows.
    if la <= lb:
        for j in range(min(la, n)):
            m = min(lb, n - j)
            out[..., j : j + m] += a[j] * b[..., :m]
    else:
        for j in range(min(lb, n)):
            m = min(la, n - j)
            out[..., j : j + m] += b[..., j : j + 1] * a[:m]


def _overlap_add(a: Any, b: Any, n: int, out: Any) -> None:
    """Short kernel a, long signal b: blockwise FFT (overlap-add), all blocks at once.

    Each block of B >= 8 la samples is convolved on its own, so the FFT error
    of an output sample scales with the signal in its own block (about
    ``eps * ||a||_2 * ||b_block||_2``) rather than with the whole signal,
    which matters when b grows by orders of magnitude along the axis.
    """
    la = a.shape[0]
    lb = min(b.shape[-1], n)
    block = max(8 * la, _OA_BLOCK)
    nb = -(-lb // block)
    size = sfft.next_fast_len(block + la - 1, real=not np.iscomplexobj(out))
    # blocks laid out directly with their zero padding (no copy inside the FFT)
    blocks = np.zeros((*b.shape[:-1], nb, size), dtype=out.dtype)
    full = (lb // block) * block
    blocks[..., : lb // block, :block] = b[..., :full].reshape(*b.shape[:-1], lb // block, block)
    if full < lb:
        blocks[..., nb - 1, : lb - full] = b[..., full:lb]
    if np.iscomplexobj(out):
        y = sfft.ifft(sfft.fft(blocks, axis=-1) * sfft.fft(a, size), size, axis=-1)
    else:
        y = sfft.irfft(sfft.rfft(blocks, axis=-1) * sfft.rfft(a, size), size, axis=-1)
    acc = np.zeros((*b.shape[:-1], nb + 1, block), dtype=out.dtype)
    acc[..., :nb, :] = y[..., :block]
    acc[..., 1:, : la - 1] += y[..., block : block + la - 1]
    flat = acc.reshape(*b.shape[:-1], (nb + 1) * block)
    m = min(n, flat.shape[-1])
    out[..., :m] = flat[..., :m]
    # The first block (the largest dynamic range when b grows) is summed directly.
    first = min(n, block)
    head = np.zeros((*b.shape[:-1], first), dtype=out.dtype)
    _direct_convolve(a, b[..., :first], first, head)
    out[..., :first] = head


def causal_convolve(a: Any, b: Any, n: int | None = None) -> Any:
    """First ``n`` samples of the causal convolution of ``a`` and ``b``.

    Computes ``c_k = sum_{j=0}^{k} a_j b_{k-j}`` for ``k = 0..n-1``.

    Parameters
    ----------
    a : array_like, shape (la,)
        Kernel (for example GL weights, Book eq. (2.42)); real or complex.
    b : array_like, shape (..., lb)
        Signal(s); the convolution runs along the last axis.
    n : int, optional
        Number of output samples, n >= 0; default ``lb``.

    Returns
    -------
    c : numpy.ndarray, shape (..., n)
        ``c_k = sum_{j=0}^{k} a_j b_{k-j}`` with a and b taken as zero past
        their ends; float64 when both inputs are real, complex128 otherwise.

    Raises
    ------
    TypeError
        If ``a`` or ``b`` is not numeric, or ``n`` is not an integer.
    ValueError
        If ``a`` is not 1-D, ``b`` is 0-D or ``n < 0``.

    Notes
    -----
    The direct sum is used when the shorter sequence has at most 48 entries or
    the work ``min(la, lb) * n`` is at most 65536. A kernel with ``8 la <= n``
    goes by blockwise FFT (overlap-add, blocks of ``max(8 la, 8192)``, the
    first block summed directly), a
    longer one by one zero-padded FFT product whose first 32 taps are summed
    directly when they carry most of the kernel (``||a_head||_2 >
    ||a_tail||_2``, a decaying kernel): O(n log n) in all cases (scipy.fft).
    Accuracy per sample: about
    ``eps * sum_j |a_j b_{k-j}|`` for the direct sum, ``eps * ||a||_2 *
    ||b_block||_2`` (b restricted to the sample's block) for overlap-add, and
    ``eps * ||a_tail||_2 * ||b||_2`` (an absolute error, uniform over k) for
    the long-kernel FFT, where ``a_tail`` is a without its first 32 taps
    (``sqrt(2) eps * ||a_tail||_2 * ||b||_2`` at most when they are not split off).
    A constant signal (``b_k = b_0`` for k < n, e.g. a unit step) with a
    one-signed real kernel (e.g. GL weights of negative order, Book eq.
    (2.43)) is a cumulative sum ``b_0 sum_{j<=k} a_j``, O(n), with relative
    error about ``sqrt(k) eps`` in every sample (at most ``k eps``).

    References
    ----------
    Book §2.2.2, eqs. (2.34)–(2.35) (the GL sum as a convolution).

    Examples
    --------
    >>> causal_convolve([1.0, 1.0], [1.0, 2.0, 3.0])
    array([1., 3., 5.])
    """
    a_arr = _as_numeric("a", a)
    b_arr = _as_numeric("b", b)
    if a_arr.ndim != 1:
        raise ValueError(f"a must be 1-dimensional, got shape {a_arr.shape}")
    if b_arr.ndim < 1:
        raise ValueError(f"b must be at least 1-dimensional, got shape {b_arr.shape}")
    lb = b_arr.shape[-1]
    n_out = lb if n is None else check_int("n", n, ge=0)
    dtype = np.result_type(a_arr, b_arr, np.float64)
    out = np.zeros((*b_arr.shape[:-1], n_out), dtype=dtype)
    if n_out == 0 or a_arr.size == 0 or lb == 0 or out.size == 0:
        return out
    a_arr = a_arr[:n_out].astype(dtype, copy=False)
    b_arr = b_arr[..., :n_out].astype(dtype, copy=False)
    short = min(a_arr.shape[0], b_arr.shape[-1])
    if short <= _DIRECT_TAPS or short * n_out <= _DIRECT_WORK:
        _direct_convolve(a_arr, b_arr, n_out, out)
        return out
    if (
        b_arr.shape[-1] == n_out
        and a_arr.dtype.kind == "f"
        and bool(np.all(b_arr == b_arr[..., :1]))
        and (bool(np.all(a_arr >= 0)) or bool(np.all(a_arr <= 0)))
    ):
        # constant signal (a step), one-signed kernel: a cumulative sum, O(n),
        # accurate relative to every sample (no cancellation)
        s = np.zeros(n_out, dtype=dtype)
        s[: a_arr.shape[0]] = a_arr
        out[...] = b_arr[..., :1] * np.cumsum(s)
        return out
    # Head-direct / tail-FFT split: the FFT error is ~eps*||a||*||b|| in every
    # sample, so the large leading taps of a decaying kernel are summed directly
    # (error relative to the local terms) and only the small tail goes by FFT.
    if 8 * a_arr.shape[0] <= n_out:
        _overlap_add(a_arr, b_arr, n_out, out)
        return out
    head = _HEAD_TAPS
    if np.linalg.norm(a_arr[:head]) <= np.linalg.norm(a_arr[head:]):
        # a growing kernel: the split would not shrink the error bound (by
        # more than sqrt(2)), so one FFT product does it
        return _fft_convolve(a_arr, b_arr, n_out)
    _direct_convolve(a_arr[:head], b_arr, n_out, out)
    if a_arr.shape[0] > head:
        res = _fft_convolve(a_arr[head:], b_arr[..., : n_out - head], n_out - head)
        out[..., head : head + res.shape[-1]] += res
    return out


def _check_first_column(c: Any) -> Any:
    c_arr = _as_numeric("c", c)
    if c_arr.ndim != 1 or c_arr.size == 0:
        raise ValueError(f"c must be a non-empty 1-D array, got shape {c_arr.shape}")
    if not np.isfinite(c_arr[0]) or c_arr[0] == 0:
        raise ValueError(f"c[0] must be finite and non-zero, got {c_arr[0]}")
    return c_arr


def _toeplitz_dc(c: Any, b: Any) -> Any:
    """Reference solve of T x_r = b_r (rows of b, shape (R, n)): small dense leaves.

    The fallback of :func:`_toeplitz_blocked` when its leaf check fails.
    Divide and conquer over the time axis: solve the first half, subtract its
    contribution from the right-hand side of the second half (a middle product
    of length L computed densely for L <= 512 and by a circular FFT of length L
    otherwise), solve the second half. The leaves (128 samples) use the dense
    inverse of the 128 x 128 leading block, computed by forward substitution.
    Every rounding error enters once and is propagated only by T^-1, as in
    forward substitution, so the accuracy is that of forward substitution.
    """
    n = b.shape[-1]
    dtype = np.result_type(c, b, np.float64)
    x = np.zeros(b.shape, dtype=dtype)
    if n == 0 or b.shape[0] == 0:
        return x
    rhs = np.array(b, dtype=dtype, copy=True)
    top = _DC_LEAF
    while top < n:
        top *= 2
    size = top
    cc = np.zeros(size, dtype=dtype)
    m = min(c.shape[0], n)
    cc[:m] = c[:m]
    leaf = min(_DC_LEAF, n)
    t_leaf = sla.toeplitz(cc[:leaf], np.zeros(leaf, dtype=dtype))
    inv_leaf_t = np.ascontiguousarray(
        sla.solve_triangular(t_leaf, np.eye(leaf, dtype=dtype), lower=True).T
    )
    real = not np.iscomplexobj(cc)
    dense: dict[int, Any] = {}
    spectra: dict[int, Any] = {}

    def update(length: int, x_lo: Any) -> Any:
        half = length // 2
        if length <= _DENSE_UPDATE:
            if length not in dense:
                idx = half + np.arange(half)[:, None] - np.arange(half)[None, :]
                dense[length] = np.ascontiguousarray(cc[idx].T)
            return x_lo @ dense[length]
        if length not in spectra:
            seg = np.zeros(length, dtype=dtype)
            k = min(length, size)
            seg[:k] = cc[:k]
            spectra[length] = sfft.rfft(seg) if real else sfft.fft(seg)
        if real:
            y = sfft.irfft(sfft.rfft(x_lo, length, axis=-1) * spectra[length], length, axis=-1)
        else:
            y = sfft.ifft(sfft.fft(x_lo, length, axis=-1) * spectra[length], length, axis=-1)
        return y[:, half:]

    def solve(lo: int, hi: int) -> None:
        if lo >= n:
            return
        length = hi - lo
        if length <= _DC_LEAF:
            e = min(hi, n)
            k = e - lo
            x[:, lo:e] = rhs[:, lo:e] @ inv_leaf_t[:k, :k]
            return
        mid = lo + length // 2
        solve(lo, mid)
        if mid < n:
            e = min(hi, n)
            rhs[:, mid:e] -= update(length, x[:, lo:mid])[:, : e - mid]
            solve(mid, hi)

    with np.errstate(over="ignore", invalid="ignore"):
        solve(0, top)
    return x


def _filter_solve(c: Any, b: Any) -> Any:
    """Forward substitution (an all-pole IIR filter, scipy.signal.lfilter) of T x_r = b_r."""
    import scipy.signal as ssig
    n = b.shape[-1]
    cc = np.zeros(n, dtype=b.dtype)
    m = min(n, c.shape[0])
    cc[:m] = c[:m]
    return np.asarray(ssig.lfilter(np.ones(1, dtype=b.dtype), cc, b, axis=-1), dtype=b.dtype)


def _leaf_size(n: int) -> int:
    """Leaf length B: n / 2^k rounded up to an FFT-friendly size, B <= about _LEAF."""
    k = 1
    while n > _LEAF << k:
        k += 1
    return int(sfft.next_fast_len(-(-n // (1 << k)), real=True))


def _toeplitz_blocked(c: Any, b: Any, unit: bool = False, check: bool = True) -> Any:
    """Solve the lower-triangular Toeplitz systems T x_r = b_r (rows of b, shape (R, n)).

    ``b`` has the working dtype and is overwritten (it holds the running
    right-hand side). ``unit`` says that b is the single row e_0 (series
    inversion), which saves the first leaf and one transform. With ``check``
    the leaf inverse is checked first and None is returned when it fails.

    Divide and conquer over the time axis, run left to right over leaves of
    B <= 4096 samples: the leaf solve is the product with g_B, the first B
    coefficients of 1/c (the inverse of the leading block is the Toeplitz
    matrix of g_B; g_B comes from the same algorithm, recursively, and
    systems of at most 256 rows go by forward substitution). After leaf j
    the block [mid - half, mid), mid = (j + 1) B, half = B * lowbit(j + 1),
    is complete and its contribution to [mid, mid + half) is subtracted from
    the right-hand side: a middle product computed by one circular FFT of
    length 2 half (less at the end). This is the binary divide and conquer
    unrolled: every sample of x enters one update per level. Every rounding
    error enters once and is propagated only by T^-1, as in forward
    substitution, so the accuracy is that of forward substitution.
    """
    rows, n = b.shape
    if n <= _FILTER_MAX:
        return _filter_solve(c, b)
    dtype = b.dtype
    real = dtype.kind != "c"
    fwd = sfft.rfft if real else sfft.fft
    inv = sfft.irfft if real else sfft.ifft
    blk = _leaf_size(n)
    e0 = np.zeros((1, blk), dtype=dtype)
    e0[0, 0] = 1.0
    g = _toeplitz_blocked(c[:blk], e0, unit=True, check=False)[0]
    g_hat = fwd(g, 2 * blk)
    if check:
        # T_B g_B = e_0 + res, so a leaf solve leaves the residual -res * r_j
        # (plus its FFT rounding) in block j: both must stay near eps. The
        # residual of g_B covers the leaves that computed it.
        res = inv(fwd(c[:blk], 2 * blk) * g_hat, 2 * blk)[:blk]
        res[0] -= 1.0
        bound = float(np.sum(np.abs(res))) + _EPS * float(
            np.sum(np.abs(c[:blk])) * np.linalg.norm(g) * np.sqrt(blk)
        )
        if not bound <= _LEAF_RESIDUAL:
            return None
    spectra: dict[int, Any] = {}
    x = np.zeros((rows, n), dtype=dtype)
    for j in range(-(-n // blk)):
        lo = j * blk
        e = min(lo + blk, n)
        if unit and j == 0:
            x[0, :e] = g[:e]
        else:
            leaf = fwd(b[:, lo:e], 2 * blk, axis=-1)
            leaf *= g_hat
            x[:, lo:e] = inv(leaf, 2 * blk, axis=-1)[:, : e - lo]
        q = j + 1
        mid = q * blk
        if mid >= n:
            break
        half = blk * (q & -q)
        need = min(half, n - mid)
        size = 2 * half if need == half else int(sfft.next_fast_len(half + need, real=real))
        c_hat = spectra.get(size)
        if c_hat is None:
            c_hat = spectra[size] = fwd(c[:size], size)
        if unit and q == 1 and size == 2 * blk:
            prod = (g_hat * c_hat)[None, :]
        else:
            prod = fwd(x[:, mid - half : mid], size, axis=-1)
            prod *= c_hat
        b[:, mid : mid + need] -= inv(prod, size, axis=-1)[:, half : half + need]
    return x


def _toeplitz_solve(c: Any, b: Any, unit: bool = False) -> Any:
    """:func:`_toeplitz_blocked` on a copy of b (R, n), with overflow left to the caller."""
    dtype = np.result_type(c, b, np.float64)
    rhs = np.array(b, dtype=dtype, copy=True)
    if rhs.shape[-1] == 0 or rhs.shape[0] == 0:
        return rhs
    cc = np.asarray(c, dtype=dtype)
    with np.errstate(over="ignore", invalid="ignore"):
        x = _toeplitz_blocked(cc, rhs.copy(), unit)
        return _toeplitz_dc(cc, rhs) if x is None else x


def series_inverse(c: Any, n: int) -> Any:
    """First ``n`` coefficients of the power series ``1 / c(z)``.

    Parameters
    ----------
    c : array_like, shape (m,)
        Coefficients of c(z) = c_0 + c_1 z + ..., with c_0 != 0; real or
        complex.
    n : int
        Number of coefficients wanted, n >= 0.

    Returns
    -------
    g : numpy.ndarray, shape (n,)
        Coefficients with ``c * g = 1 + O(z^n)``.

    Raises
    ------
    TypeError
        If ``c`` is not numeric or ``n`` is not an integer.
    ValueError
        If ``c`` is empty or not 1-D, ``c_0`` is zero or not finite, or
        ``n < 0``.
    NumericalError
        If the coefficients overflow (1/c(z) has a pole well inside the
        unit disc).

    Notes
    -----
    Solves the lower-triangular Toeplitz system T g = e_0 with
    :func:`toeplitz_lower_solve`'s divide-and-conquer algorithm (see there):
    O(n log^2 n) time, with the accuracy of forward substitution. Its fast
    path solves leaves of up to 4096 samples with the product by the leading
    inverse, which is Newton's iteration g <- g (2 - c g) when the leaf is
    half the length; it is used only when the residual of that leaf inverse
    is at rounding level. When 1/c(z) grows (c(1) ~ 0, as for GL weights of
    order alpha > 1) the residual grows at every doubling (Newton alone:
    relative error 6e-2 at n = 10^5 for alpha = 1.5), the check fails and the
    reference divide and conquer with 128-sample dense leaves is used
    (3.5e-10 there).

    References
    ----------
    Book §2.2.2, eq. (2.35): the implicit GL scheme is the series division
    y = q / w; eq. (2.38) is its forward-substitution form.

    Examples
    --------
    >>> series_inverse([1.0, -1.0], 4)
    array([1., 1., 1., 1.])
    """
    c_arr = _check_first_column(c)
    m_req = check_int("n", n, ge=0)
    dtype = np.result_type(c_arr, np.float64)
    e0 = np.zeros((1, m_req), dtype=dtype)
    if m_req:
        e0[0, 0] = 1.0
    g = _toeplitz_solve(c_arr.astype(dtype, copy=False), e0, unit=m_req > 0)[0]
    if np.all(np.isfinite(c_arr)) and not np.all(np.isfinite(g)):
        raise NumericalError(
            "series_inverse overflowed: the coefficients of 1/c(z) grow beyond float range"
        )
    return g


def toeplitz_lower_solve(c: Any, b: Any) -> Any:
    """Solve ``T x = b`` for the lower-triangular Toeplitz T with first column c.

    Parameters
    ----------
    c : array_like, shape (m,)
        First column of T, c[0] != 0; entries past m are zero. Real or complex.
    b : array_like, shape (..., n)
        Right-hand side(s) along the last axis; real or complex.

    Returns
    -------
    x : numpy.ndarray, shape (..., n)
        Solution with ``sum_{j<=k} c_j x_{k-j} = b_k`` for every k.

    Raises
    ------
    TypeError
        If ``c`` or ``b`` is not numeric.
    ValueError
        If ``c`` is empty or ``c[0]`` is zero or not finite, or ``b`` is 0-D.
    NumericalError
        If finite input gives a non-finite solution (overflow).

    Notes
    -----
    Divide and conquer over time: solve the first half, subtract its
    contribution to the second half (a middle product by one circular FFT),
    solve the second half. The recursion is unrolled left to right over
    leaves of B samples (n / 2^k, at most about 4096, an FFT-friendly
    length); a leaf is solved by the product with g_B, the first B
    coefficients of 1/c (computed by the same algorithm; at most 256 rows go
    by forward substitution, ``scipy.signal.lfilter``). The leaf inverse is
    accepted only if ``||c_B * g_B - e_0||_1 + eps ||c_B||_1 ||g_B||_2
    sqrt(B) <= 2e-12`` (its residual relative to the leaf's right-hand side,
    FFT rounding included); otherwise (ill-conditioned T, 1/c(z) growing)
    the reference divide and conquer runs instead: dense blocks of at most
    512 samples, 128-sample leaves with the dense inverse of the leading
    block. O(n log^2 n) time, O(n) memory, all right-hand sides at once.
    Each rounding error is propagated only by T^-1, as in forward
    substitution (Book eq. (2.38)), so the result agrees with it to about
    ``eps * cond(T)``. Checked against forward substitution in extended
    precision at n = 10^4: below 1e-12 relative in the max-norm for GL
    weights of order 0.5 and -0.5, for order 1.5 with c_0 shifted by 1e-3
    and for the integral-form column of 1/(0.8 s^2.2 + 0.5 s^0.9 + 1) (3e-12
    at n = 10^5, reference divide and conquer 5e-12); for pure order-1.5
    weights cond(T) ~ n^1.5 and the error is 3e-11, as for forward
    substitution in double. About 2 ms at n = 2 10^4
    and 0.2 s at n = 10^6 (one core) on the fast path.

    References
    ----------
    Book §2.2.2, eq. (2.35) (implicit GL scheme); eq. (2.38) is its
    forward-substitution form. The blocked recursion is the "relaxed"
    (online) multiplication of J. van der Hoeven, "Relax, but don't be too
    lazy", J. Symb. Comput. 34 (2002), applied to power-series division.

    Examples
    --------
    >>> toeplitz_lower_solve([1.0, -1.0], [1.0, 1.0, 1.0])
    array([1., 2., 3.])
    """
    c_arr = _check_first_column(c)
    b_arr = _as_numeric("b", b)
    if b_arr.ndim < 1:
        raise ValueError(f"b must be at least 1-dimensional, got shape {b_arr.shape}")
    shape = b_arr.shape
    n = shape[-1]
    dtype = np.result_type(c_arr, b_arr, np.float64)
    rows = int(np.prod(shape[:-1], dtype=np.int64))
    x = _toeplitz_solve(c_arr.astype(dtype, copy=False), b_arr.reshape(rows, n))
    finite_in = np.all(np.isfinite(c_arr)) and np.all(np.isfinite(b_arr))
    if finite_in and not np.all(np.isfinite(x)):
        raise NumericalError(
            "toeplitz_lower_solve overflowed: the solution grows beyond float range"
        )
    return x.reshape(shape)
