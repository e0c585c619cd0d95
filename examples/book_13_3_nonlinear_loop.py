"""Book §13.3: a nonlinear FO loop with saturation as a python-control block diagram
=================================================================================

Plant D^0.8 y = -y + u (the FOTF 1/(s^0.8 + 1), GL discretization), PI
controller, actuator saturation |u| <= 1.5, unit step reference. The block
diagram uses focontrol.sim blocks composed with control.interconnect; a
one-sample measurement delay breaks the algebraic loop (the discrete
analogue of the low-pass filter Book §13.3.1 appends to its Oustaloup
block). Validation as Book §13.3.3 recommends, against an independent
method: the Caputo FODE of the same loop solved by focontrol.solve_fode.
"""

from __future__ import annotations

import control
import numpy as np

import focontrol as foc
from focontrol.approx import DiscreteFilter
from focontrol.sim import fo_block, saturation, unit_delay

ALPHA, KP, KI, UMAX = 0.8, 2.0, 3.0, 1.5


def block_diagram(dt: float, tf: float) -> tuple[np.ndarray, np.ndarray]:
    n = round(tf / dt) + 1
    plant = fo_block(foc.fotf(f"1/(s^{ALPHA}+1)"), dt, method="gl", N=n, inputs="u", outputs="y")
    pi = fo_block(DiscreteFilter([KP + KI * dt, -KP], [1.0, -1.0], dt), inputs="e", outputs="v")
    loop = control.interconnect(
        [
            plant,
            pi,
            saturation(-UMAX, UMAX, inputs="v", outputs="u"),
            unit_delay(dt, inputs="y", outputs="ym"),
            control.summing_junction(["r", "-ym"], "e", dt=None),
        ],
        inplist=["r"],
        outlist=["y"],
    )
    t = np.arange(n) * dt
    return t, np.asarray(control.input_output_response(loop, t, np.ones(n)).outputs)


def fode(tf: float, h: float = 1e-3) -> tuple[np.ndarray, np.ndarray]:
    def f(t: float, x: np.ndarray) -> np.ndarray:
        e = 1.0 - x[0]
        return np.array([-x[0] + min(max(KP * e + KI * x[1], -UMAX), UMAX), e])

    r = foc.solve_fode(f, (0.0, tf), np.zeros(2), [ALPHA, 1.0], h=h)
    return r.t, r.y[0]


if __name__ == "__main__":
    t_ref, y_ref = fode(3.0)
    for dt in (0.04, 0.02, 0.01):
        t, y = block_diagram(dt, 3.0)
        err = np.max(np.abs(y - np.interp(t, t_ref, y_ref)))
        print(f"T = {dt:5.3f} s: max |block diagram - solve_fode| = {err:.4f} (first order in T)")
    print(f"y(3) = {y_ref[-1]:.4f} (solve_fode, pi-trapz, h = 1e-3)")
