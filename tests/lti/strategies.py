"""Hypothesis strategies for random FO models (shared by the lti tests)."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from focontrol.lti import FOTF, FPoly

coeff = st.one_of(
    st.floats(0.1, 10.0),
    st.floats(-10.0, -0.1),
    st.sampled_from([1.0, -1.0, 2.0, 0.5, 3.0]),
)
# Orders and delays are rounded to 1e-6 so that two of them are either equal
# or far apart compared with ORDER_TOL (1e-10), within which FPoly merges
# terms by design; near-equal pairs such as 0 and 1e-10 made the pointwise
# identities fail by the merge error, not by a defect.
order = st.one_of(
    st.integers(0, 30).map(lambda k: k / 10.0),
    st.floats(0.0, 3.0, allow_nan=False).map(lambda a: round(a, 6)),
)
delay = st.one_of(
    st.just(0.0),
    st.floats(0.0, 2.0).map(lambda d: round(d, 6)),
    st.sampled_from([0.5, 0.1, 1.0]),
)


@st.composite
def fpolys(draw: st.DrawFn, max_terms: int = 4, delays: bool = False) -> FPoly:
    n = draw(st.integers(1, max_terms))
    c = [draw(coeff) for _ in range(n)]
    a = [draw(order) for _ in range(n)]
    d = [draw(delay) if delays else 0.0 for _ in range(n)]
    p = FPoly(c, a, d)
    if p.is_zero():  # all terms cancelled: use a constant
        return FPoly([1.0], [0.0])
    return p


@st.composite
def fotfs(draw: st.DrawFn, delays: bool = False) -> FOTF:
    num = draw(fpolys(delays=delays))
    den = draw(fpolys(delays=delays))
    tau = draw(delay) if delays else 0.0
    return FOTF(num, None, den, None, tau)


# evaluation points away from the negative real axis and the origin
S_POINTS = np.array([0.3 + 0.7j, 2.0 - 1.0j, -0.5 + 1.5j, 10.0j, 0.05 + 0.1j, 1.0 + 0.0j])
