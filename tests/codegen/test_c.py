"""Tests of focontrol.codegen.to_c: compile with gcc and compare with Python (Book §12.2)."""

from __future__ import annotations

import ctypes
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from focontrol.approx import DiscreteFilter, discretize
from focontrol.codegen import CCode, to_c
from focontrol.realtime import FOPIDController

GCC = shutil.which("gcc")
needs_gcc = pytest.mark.skipif(GCC is None, reason="gcc not available")
RNG = np.random.default_rng(2024)

_FILTER_WRAPPER = """
#include "{name}.h"
void run({t} const *x, {t} *y, int n)
{{
    {name}_t st;
    int k;
    {name}_init(&st);
    for (k = 0; k < n; ++k) y[k] = {name}_step(&st, x[k]);
}}
"""

_CTL_WRAPPER = """
#include "{name}.h"
void run({t} const *r, {t} const *m, {t} *u, int n)
{{
    {name}_t st;
    int k;
    {name}_init(&st);
    for (k = 0; k < n; ++k) u[k] = {name}_update(&st, r[k], m[k]);
}}
"""


def _build(code: CCode, wrapper: str, tmp: Path) -> ctypes.CDLL:
    code.write(tmp)
    (tmp / "wrap.c").write_text(wrapper.format(name=code.name, t=code.dtype))
    lib = tmp / f"lib{code.name}.so"
    subprocess.run(
        [
            GCC,
            "-std=c99",
            "-pedantic",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-O2",
            "-shared",
            "-fPIC",
            str(tmp / f"{code.name}.c"),
            str(tmp / "wrap.c"),
            "-o",
            str(lib),
        ],
        check=True,
        capture_output=True,
        text=True,
    )
    return ctypes.CDLL(str(lib))


def _ptr(a: np.ndarray, ctype: type) -> object:
    return a.ctypes.data_as(ctypes.POINTER(ctype))


def _run_filter(f: DiscreteFilter, x: np.ndarray, dtype: str, tmp: Path) -> np.ndarray:
    lib = _build(to_c(f, "flt", dtype), _FILTER_WRAPPER, tmp)
    npt, ct = (np.float64, ctypes.c_double) if dtype == "double" else (np.float32, ctypes.c_float)
    xx = np.ascontiguousarray(x, dtype=npt)
    y = np.zeros_like(xx)
    lib.run(_ptr(xx, ct), _ptr(y, ct), ctypes.c_int(xx.size))
    return y.astype(float)


_FILTERS = [
    pytest.param(lambda: discretize(0.5, 1e-3, method="sts", memory=0.1), id="sts-fir101"),
    pytest.param(lambda: discretize(0.8, 1e-3, method="gl", N=1000), id="gl-fir1001"),
    pytest.param(lambda: discretize(0.5, 0.01, method="tustin-cfe", N=7), id="tustin-cfe-sos"),
    pytest.param(
        lambda: discretize(0.5, 0.01, method="oustaloup-matched", N=6, wb=1.0, wh=150.0),
        id="oustaloup-sos",
    ),
    pytest.param(lambda: discretize(-0.5, 0.1, method="irid", N=5), id="irid-sos-from-roots"),
    pytest.param(lambda: discretize(-0.5, 0.01, method="gl", N=60), id="gl-allpole-df2t"),
]


@needs_gcc
@pytest.mark.parametrize("make", _FILTERS)
def test_c_filter_double_matches_python(make: object, tmp_path: Path) -> None:
    f = make()  # type: ignore[operator]
    x = RNG.standard_normal(3000)
    y = _run_filter(f, x, "double", tmp_path)
    # same structure as Python: stream (FIR/zpk-SOS) or sosfilt (SOS from roots) or lfilter
    if f.is_fir or f.has_zpk:
        ref = f.lfilter(x)
    elif f.order <= 24:
        ref = f.sosfilt(x)
    else:
        ref = f.lfilter(x)
    scale = np.max(np.abs(ref))
    np.testing.assert_allclose(y, ref, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(y, f.lfilter(x), rtol=0, atol=1e-9 * scale)


@needs_gcc
@pytest.mark.parametrize("make", _FILTERS[:4])
def test_c_filter_float_matches_python(make: object, tmp_path: Path) -> None:
    f = make()  # type: ignore[operator]
    x = RNG.standard_normal(2000)
    y = _run_filter(f, x, "float", tmp_path)
    ref = f.lfilter(x)
    np.testing.assert_allclose(y, ref, rtol=0, atol=1e-5 * np.max(np.abs(ref)))


@needs_gcc
@pytest.mark.parametrize("dtype", ["double", "float"])
@pytest.mark.parametrize(
    "kw",
    [
        pytest.param({"method": "sts", "memory": 0.1, "u_min": -1.5, "u_max": 1.5}, id="sts-sat"),
        pytest.param(
            {
                "method": "sts",
                "memory": 0.05,
                "b": 0.0,
                "derivative_on": "measurement",
                "anti_windup": "back-calculation",
                "u_max": 2.0,
                "u_min": -2.0,
            },
            id="ipd",
        ),
        pytest.param({"method": "gl", "N": 200, "integral": "direct"}, id="gl-direct"),
        pytest.param({"method": "tustin-cfe", "N": 5, "u_max": 1.0}, id="cfe"),
    ],
)
def test_c_controller_matches_update(kw: dict, dtype: str, tmp_path: Path) -> None:
    ctl = FOPIDController(0.98, 18.0, -0.003, 0.7, 0.6, 1e-3, **kw)
    lib = _build(to_c(ctl, "ctl", dtype), _CTL_WRAPPER, tmp_path)
    n = 2000
    r = np.where(np.arange(n) > 20, 1.0, 0.0)
    m = np.cumsum(RNG.standard_normal(n)) * 1e-2
    ref = np.array([ctl.update(float(a), float(b)) for a, b in zip(r, m, strict=True)])
    npt, ct = (np.float64, ctypes.c_double) if dtype == "double" else (np.float32, ctypes.c_float)
    rr, mm = (np.ascontiguousarray(v, dtype=npt) for v in (r, m))
    u = np.zeros(n, dtype=npt)
    lib.run(_ptr(rr, ct), _ptr(mm, ct), _ptr(u, ct), ctypes.c_int(n))
    tol = 1e-12 if dtype == "double" else 1e-5
    np.testing.assert_allclose(u.astype(float), ref, rtol=0, atol=tol * np.max(np.abs(ref)))


def test_coefficients_printed_with_full_precision() -> None:
    f = DiscreteFilter([0.1 + 1e-17, 1 / 3], [1.0], 0.01)
    code = to_c(f, "p")
    assert repr(1 / 3) in code.source
    assert "p_t" in code.header and "void p_init(p_t *st);" in code.header
    assert "malloc" not in code.source
    assert repr(code).startswith("CCode(name='p'")


def test_to_c_rejects_name() -> None:
    f = DiscreteFilter([1.0], [1.0], 0.01)
    with pytest.raises(ValueError, match="name must be a C identifier"):
        to_c(f, "1abc")
    with pytest.raises(ValueError, match="name must be a C identifier"):
        to_c(f, "double")


def test_to_c_rejects_dtype() -> None:
    with pytest.raises(ValueError, match="dtype must be one of 'double', 'float'"):
        to_c(DiscreteFilter([1.0], [1.0], 0.01), "f", dtype="long double")


def test_to_c_rejects_obj() -> None:
    with pytest.raises(TypeError, match="obj must be a DiscreteFilter or an FOPIDController"):
        to_c(np.ones(3), "f")  # type: ignore[arg-type]


_CTL_STATUS_WRAPPER = """
#include "{name}.h"
void run({t} const *r, {t} const *m, {t} *u, int *status, unsigned long *count, int n)
{{
    {name}_t st;
    int k;
    {name}_init(&st);
    for (k = 0; k < n; ++k) {{
        u[k] = {name}_update(&st, r[k], m[k]);
        status[k] = st.status;
        count[k] = st.rejected_samples;
    }}
}}
"""


@needs_gcc
@pytest.mark.parametrize("dtype", ["double", "float"])
def test_c_controller_rejects_non_finite_samples(dtype: str, tmp_path: Path) -> None:
    # issue 10 item 15: NaN/inf samples must not poison the generated controller either
    kw = {"method": "sts", "memory": 0.05, "u_min": -2.0, "u_max": 2.0}
    ctl = FOPIDController(0.98, 18.0, -0.003, 0.7, 0.6, 1e-3, **kw)
    lib = _build(to_c(ctl, "ctl", dtype), _CTL_STATUS_WRAPPER, tmp_path)
    n = 600
    r = np.where(np.arange(n) > 20, 1.0, 0.0)
    m = np.cumsum(RNG.standard_normal(n)) * 1e-2
    m[[100, 101, 400]] = [np.nan, np.inf, -np.inf]
    r[250] = np.nan
    ref = np.array([ctl.update(float(a), float(b)) for a, b in zip(r, m, strict=True)])
    npt, ct = (np.float64, ctypes.c_double) if dtype == "double" else (np.float32, ctypes.c_float)
    rr, mm = (np.ascontiguousarray(v, dtype=npt) for v in (r, m))
    u = np.zeros(n, dtype=npt)
    status = np.zeros(n, dtype=np.intc)
    count = np.zeros(n, dtype=np.uint64 if ctypes.sizeof(ctypes.c_ulong) == 8 else np.uint32)
    lib.run(
        _ptr(rr, ct), _ptr(mm, ct), _ptr(u, ct), _ptr(status, ctypes.c_int),
        _ptr(count, ctypes.c_ulong), ctypes.c_int(n),
    )  # fmt: skip
    assert np.all(np.isfinite(u))
    assert u[100] == u[101] == u[99] and u[250] == u[249] and u[400] == u[399]
    expected = np.zeros(n, dtype=int)
    expected[[100, 101, 400]] = 2
    expected[250] = 1
    np.testing.assert_array_equal(status, expected)
    assert count[-1] == 4 and count[99] == 0 and count[100] == 1 and count[250] == 3
    assert ctl.rejected_samples == 4
    tol = 1e-12 if dtype == "double" else 1e-5
    np.testing.assert_allclose(u.astype(float), ref, rtol=0, atol=tol * np.max(np.abs(ref)))


def test_c_controller_refuses_fast_math() -> None:
    code = to_c(FOPIDController(1.0, 0.5, 0.1, 0.8, 0.6, 0.01, N=5), "ctl")
    assert "#include <math.h>" in code.source and "isfinite(y)" in code.source
    assert "#ifdef __FAST_MATH__" in code.source
