"""Sweep grids and seeded designs: Cartesian order, LHS strata, Monte-Carlo draws, bad input."""

from __future__ import annotations

import inspect
from typing import Any

import numpy as np
import pytest
from numpydoc.docscrape import FunctionDoc

import focontrol.sweep as fs
from focontrol.sweep._grid import expand


def test_expand_cartesian_and_point_list() -> None:
    names, pts = expand({"a": [1, 2], "b": ("x", "y", "z")})
    assert names == ("a", "b") and len(pts) == 6
    assert pts[0] == {"a": 1, "b": "x"} and pts[1] == {"a": 1, "b": "y"}
    names, pts = expand([{"b": np.float64(0.5), "a": np.int64(3)}])
    assert names == ("b", "a") and pts == ({"b": 0.5, "a": 3},)
    assert type(pts[0]["a"]) is int and type(pts[0]["b"]) is float
    _, pts = expand({"a": np.array([0.1, 0.2]), "f": [True]})
    assert pts[1] == {"a": 0.2, "f": True}


@pytest.mark.parametrize("n", [1, 7, 64])
def test_latin_hypercube_has_one_point_per_stratum(n: int) -> None:
    d = fs.latin_hypercube({"K": (2.0, 4.0), "L": (-1.0, 1.0)}, n, seed=3)
    assert len(d) == n and d.names == ("K", "L") and d.kind == "latin_hypercube"
    for name, (lo, hi) in (("K", (2.0, 4.0)), ("L", (-1.0, 1.0))):
        u = (np.array([p[name] for p in d.points]) - lo) / (hi - lo)
        strata = np.floor(u * n).astype(int)
        assert sorted(strata.tolist()) == list(range(n))
    assert fs.latin_hypercube({"K": (2.0, 4.0), "L": (-1.0, 1.0)}, n, seed=3).points == d.points


def test_monte_carlo_uniform_and_scipy_distributions() -> None:
    stats = pytest.importorskip("scipy.stats")
    d = fs.monte_carlo({"K": (2.75, 3.75), "z": stats.norm(5.0, 2.0)}, 4000, seed=11)
    K = np.array([p["K"] for p in d.points])
    z = np.array([p["z"] for p in d.points])
    assert K.min() >= 2.75 and K.max() < 3.75
    # sample moments within 5 standard errors of the distribution's
    assert abs(K.mean() - 3.25) < 5 * (1 / np.sqrt(12)) / np.sqrt(4000)
    assert abs(z.mean() - 5.0) < 5 * 2.0 / np.sqrt(4000)
    assert abs(z.std() - 2.0) < 0.1
    assert (
        fs.monte_carlo({"K": (2.75, 3.75)}, 3, seed=1).points
        != fs.monte_carlo({"K": (2.75, 3.75)}, 3, seed=2).points
    )
    assert "n=4000" in repr(d)


@pytest.mark.parametrize(
    ("dists", "n", "exc", "match"),
    [
        pytest.param({}, 3, ValueError, "at least one parameter", id="empty"),
        pytest.param({"K": (2.0, 1.0)}, 3, ValueError, "low < high", id="reversed"),
        pytest.param({"K": (0.0, np.inf)}, 3, ValueError, "finite numbers", id="inf"),
        pytest.param({"K": "wide"}, 3, ValueError, "frozen scipy.stats", id="string"),
        pytest.param({"seed": (0.0, 1.0)}, 3, ValueError, "reserved", id="reserved"),
        pytest.param({"K": (0.0, 1.0)}, 0, ValueError, "n must be >= 1", id="n"),
        pytest.param({"K": (0.0, 1.0)}, 2.5, TypeError, "n must be an integer", id="n-float"),
        pytest.param([("K", (0, 1))], 3, TypeError, "must be a dict", id="not-dict"),
    ],
)
def test_designs_reject_bad_input(dists: Any, n: Any, exc: type, match: str) -> None:
    for make in (fs.latin_hypercube, fs.monte_carlo):
        with pytest.raises(exc, match=match):
            make(dists, n)


def _public_functions() -> list[tuple[str, Any]]:
    return [(n, getattr(fs, n)) for n in fs.__all__ if inspect.isfunction(getattr(fs, n))]


_FUNCS = _public_functions()


@pytest.mark.parametrize(("name", "func"), _FUNCS, ids=[n for n, _ in _FUNCS])
def test_public_functions_follow_the_docstring_conventions(name: str, func: Any) -> None:
    # the package-level meta-test sees foc.sweep as a module; check its functions here
    doc = FunctionDoc(func)
    assert doc["Summary"] and doc["Returns"] and doc["References"], name
    sig = inspect.signature(func)
    documented = {x.strip() for p in doc["Parameters"] for x in p.name.split(",")}
    for p in sig.parameters.values():
        assert p.kind is not inspect.Parameter.VAR_KEYWORD, name
        assert p.annotation is not inspect.Parameter.empty, f"{name}: {p.name}"
        assert p.name in documented, f"{name}: {p.name} undocumented"
        assert not isinstance(p.default, (list, dict, set)), name
    assert fs.__all__ == sorted(fs.__all__, key=lambda s: (not s[:1].isupper(), s))
    # the callable package takes the same arguments as sweep
    assert inspect.signature(fs) == inspect.signature(fs.sweep)
