"""The paper's PID^k backlash experiment (paper §5.5, Figs. 16-19), as a script
============================================================================

Runs the integer PID and PID^k (k = 0.2..0.8, L/T = 5 and 100) on the
three-inertia torsional plant with gear backlash, prints the metrics and
saves a figure. The full experiment with report is ``focontrol demo``.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from focontrol.cases import torsional_three_inertia
from focontrol.cases.paper_pidk import run_experiment
from focontrol.plot.paper_figures import time_response_figure


def main(out: Path) -> None:
    plant = torsional_three_inertia()  # Table 1 + mesh damping, friction, 8000 p/rev encoder
    runs = [run_experiment(1.0, 100, plant=plant)]
    runs += [run_experiment(k, m, plant=plant) for m in (5, 100) for k in (0.8, 0.6, 0.4, 0.2)]
    for r in runs:
        m = r.metrics
        print(
            f"{r.label:16s} residual RMS {m['residual_rms']:7.3f} rad/s "
            f"at {m['vibration_hz']:5.1f} Hz, overshoot {m['overshoot']:5.1f} %, "
            f"saturated {m['saturation_time']:.3f} s"
        )
    out.mkdir(parents=True, exist_ok=True)
    fig, _ = time_response_figure(runs[:5], "PID^k, L/T = 5 vs integer PID", omega_ref=10.0)
    fig.savefig(out / "example_paper_pidk.png", dpi=100)
    print(f"saved {out / 'example_paper_pidk.png'}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path(os.environ.get("FOCONTROL_OUT", "out")))
