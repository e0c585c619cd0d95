"""``focontrol tune METHOD PLANT ...``: every tuning method of focontrol.design.

One sub-command per tuning function, its options mapping the function's
keyword arguments one to one (an option not given leaves the library's
default). PLANT is a model (string or JSON file) for the model-based
methods; for the rules (:func:`focontrol.fmigo_rule`,
:func:`focontrol.ziegler_nichols`, :func:`focontrol.amigo`) the FOPDT plant
K e^(-Ls)/(Ts+1) as a model or its parameters ``K L T``; ``K TAU`` of
K/(s(tau s + 1)) for
:func:`focontrol.tune_fopd_motion`. The result is the
:class:`focontrol.TuningResult`: controller, parameters, the specifications
re-measured on the exact loop, success and message; ``--save FILE`` stores
the controller as ``to_dict`` JSON for the other commands. ``optimal``
shows a progress bar (one step per cost evaluation).

A new tuning function of :mod:`focontrol.design` gets an entry in
:data:`METHODS` (a test lists the functions that have none).
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ._args import add_command, number, positive_int
from ._io import CLIError, emit, format_mapping, jsonable, load_model, model_json
from ._progress import Progress

__all__ = ["METHODS", "TuneMethod", "add_parser", "run"]


@dataclass(frozen=True)
class _Opt:
    """One option: flags, the keyword argument of the function, argparse settings."""

    flag: str
    kwarg: str
    help: str
    type: Any = number
    nargs: int | str | None = None
    metavar: Any = None
    required: bool = False
    action: str | None = None


@dataclass(frozen=True)
class TuneMethod:
    """A tuning function and how its arguments appear on the command line.

    Attributes
    ----------
    function : str
        Name in :mod:`focontrol.design`.
    plant : str
        ``"model"`` (PLANT argument), ``"fopdt"`` (K L T), ``"motion"``
        (K TAU), ``"qft"`` (a JSON problem file: uncertain plant and specs)
        or ``"plant-set"`` (the same file without specs).
    help : str
        One-line description (book section).
    options : tuple
        The keyword arguments as options.
    example : str
        Example arguments after ``focontrol tune NAME``.
    """

    function: str
    plant: str
    help: str
    options: tuple[_Opt, ...]
    example: str


def _wc(required: bool = True) -> _Opt:
    return _Opt("--wc", "wc", "gain-crossover frequency, rad/s", required=required)


def _pm(required: bool = True) -> _Opt:
    return _Opt("--pm", "pm", "phase margin, degrees", required=required)


def _pair(flag: str, kwarg: str, help_: str, names: tuple[str, str]) -> _Opt:
    return _Opt(flag, kwarg, help_, nargs=2, metavar=names)


_STRUCT = "controller structure: {}"


def _number_or_flat(text: str) -> float | str:
    return "flat" if text.strip().lower() == "flat" else number(text)


#: sub-command name -> tuning method
METHODS: dict[str, TuneMethod] = {
    "fmigo": TuneMethod(
        "tune_fmigo",
        "model",
        "F-MIGO: FO PI maximizing Ki under an Ms bound (Book §5.3)",
        (
            _Opt("--ms", "ms", "maximum sensitivity bound, > 1 (default 1.4)"),
            _Opt("--lam", "lam", "integrator order 0 < lam < 2 (default: scanned)"),
            _Opt("--mp", "mp", "also bound |T| with the combined circle"),
        ),
        '"exp(-s)/(s+1)^3" --ms 1.4',
    ),
    "fmigo-rule": TuneMethod(
        "fmigo_rule",
        "fopdt",
        "F-MIGO tuning rule (5.27) for K e^(-Ls)/(Ts+1) (Book §5.4)",
        (_Opt("--lam", "lam", "order override, 0 < lam < 2"),),
        "1 0.5 2",
    ),
    "fopd-motion": TuneMethod(
        "tune_fopd_motion",
        "motion",
        "PD^mu for K/(s(tau s+1)): crossover, phase margin, flat phase (Book Ch. 6)",
        (_wc(), _pm()),
        "1 0.4 --wc 10 --pm 70",
    ),
    "fopi-margins": TuneMethod(
        "tune_fopi_margins",
        "model",
        "FO PI (Kp s + Ki)/s^lam from crossover and phase margin, max gain margin (§16.5)",
        (
            _wc(),
            _pm(),
            _Opt("--lam", "lam", "fixed order 0 < lam < 2 (default: best in --lam-range)"),
            _pair("--lam-range", "lam_range", "orders searched (default 0.01 1)", ("LO", "HI")),
            _Opt("--structure", "structure", _STRUCT.format("fpi or pid"), type=str),
        ),
        '"0.6*exp(-2.6s)/((1+10s)*(1+s))" --wc 0.2 --pm 60',
    ),
    "smith-predictor": TuneMethod(
        "tune_smith_predictor",
        "model",
        "Smith-predictor PI, FO integrator or FO PI from wc and pm (Book §16.7)",
        (
            _wc(),
            _pm(),
            _Opt("--structure", "structure", _STRUCT.format("pi, fi or fpi"), type=str),
            _Opt("--lam", "lam", "order of the fpi controller, 0 < lam < 2"),
            _Opt("--eta", "eta", "low-frequency factor (s + eta)/s, >= 0 (default 0)"),
            _pair("--lam-range", "lam_range", "orders scanned (default 0.1 1)", ("LO", "HI")),
            _Opt("--settling-time", "settling_time", "largest 5 %% settling time, s"),
            _Opt("--tfinal", "tfinal", "horizon of the nominal step simulation, s"),
        ),
        '"1.11*exp(-550s)/((1+1250s)*(1+50s))" --wc 0.001 --pm 60',
    ),
    "fopid-specs": TuneMethod(
        "tune_fopid_specs",
        "model",
        "PI^lambda D^mu meeting crossover, margin, flat phase, |T| and |S| specs (Book Ch. 7)",
        (
            _wc(),
            _pm(),
            _Opt(
                "--no-flat-phase",
                "flat_phase",
                "do not require a flat phase at wc",
                action="store_false",
            ),
            _pair("--noise", "noise", "|T| <= A dB for omega >= W", ("W", "A")),
            _pair("--disturbance", "disturbance", "|S| <= B dB for omega <= W", ("W", "B")),
            _pair("--lam-bounds", "lam_bounds", "search interval of lam", ("LO", "HI")),
            _pair("--mu-bounds", "mu_bounds", "search interval of mu", ("LO", "HI")),
            _Opt("--n-starts", "n_starts", "SLSQP starting points (default 4)", type=positive_int),
        ),
        '"3.13*exp(-50s)/(433.33s+1)" --wc 0.02 --pm 60 --no-flat-phase',
    ),
    "optimal": TuneMethod(
        "tune_optimal",
        "model",
        "minimize ITAE/ISE/IAE/ITSE of the closed-loop step (Book §13.4)",
        (
            _Opt("--structure", "structure", _STRUCT.format("fopid, pid, fopi or pi"), type=str),
            _Opt("--criterion", "criterion", "itae, ise, iae, itse or ft-itae", type=str),
            _Opt("--tfinal", "tfinal", "horizon in s"),
            _Opt("--dt", "dt", "simulation step in s"),
            _Opt("--input", "input", "setpoint or disturbance", type=str),
            _Opt("--x0", "x0", "initial parameters, in the order of the structure", nargs="+"),
            _pair("--u-limits", "u_limits", "actuator saturation", ("UMIN", "UMAX")),
            _Opt("--maxfev", "maxfev", "budget of cost evaluations", type=positive_int),
        ),
        '"1/(s+1)^5" --structure pid --maxfev 300',
    ),
    "follc": TuneMethod(
        "tune_follc",
        "model",
        "FO lead or lag compensator from error constant, crossover and margin (Book Ch. 8)",
        (
            _Opt("--kss", "Kss", "error constant lim s^n C(s) G(s) (Kp, Kv, Ka)", required=True),
            _wc(),
            _pm(),
            _Opt(
                "--alpha",
                "alpha",
                "order |alpha| in (0, 4], or 'flat' (default: the order of least "
                "high-frequency gain)",
                type=_number_or_flat,
            ),
            _Opt("--lag", "lag", "lag design: inverse (default) or literal", type=str),
            _Opt("--alpha-max", "alpha_max", "largest order searched (default 2)"),
            _Opt("--x-min", "x_min", "smallest admissible x, in (0, 1) (default 1e-4)"),
        ),
        '"2/(s*(0.5s+1))" --kss 10 --wc 5 --pm 50',
    ),
    "autotune": TuneMethod(
        "autotune_fopid",
        "model",
        "relay auto-tuning of PI^lambda D^mu from crossover and margin (Book Ch. 9, §17.3)",
        (
            _wc(),
            _pm(),
            _Opt("--d", "d", "relay amplitude, > 0 (default 1)"),
            _pair("--delays", "delays", "starting artificial delays, s", ("THETA1", "THETA0")),
            _Opt("--hysteresis", "hysteresis", "relay hysteresis, >= 0 (default 0)"),
            _Opt("--tol", "tol", "relative tolerance on the oscillation frequency (1e-3)"),
            _Opt("--zero-at", "zero_at", "PI^lambda zero at 1/wu (wu, default) or 1/wc", type=str),
            _Opt("--mu", "mu", "fixed derivative order (default: the flattest)"),
            _Opt("--x-min", "x_min", "smallest admissible x, in (0, 1) (default 1e-4)"),
            _Opt("--pm-tol", "pm_tol", "accepted phase-margin error, degrees (default 5)"),
            _Opt("--wc-tol", "wc_tol", "accepted relative crossover error (default 0.1)"),
        ),
        '"1.4*exp(-0.05s)/(s*(0.7s+1))" --wc 2.3 --pm 60 --d 6 --delays 0.1 0.04',
    ),
    "crone1": TuneMethod(
        "crone1",
        "model",
        "first-generation CRONE C0 s^alpha from crossover and margin (Book §10.1.1)",
        (
            _wc(),
            _pm(),
            _pair("--band", "band", "realization band (default wc/100, 100 wc)", ("WB", "WH")),
            _pair("--gain-range", "gain_range", "plant gain factors for the report", ("LO", "HI")),
        ),
        '"1/(s*(s+1))" --wc 1 --pm 60',
    ),
    "crone2": TuneMethod(
        "crone2",
        "model",
        "second-generation CRONE: constant-phase loop over a band (Book §10.1.2)",
        (
            _wc(),
            _Opt("--alpha", "alpha", "template order, 0 < alpha < 2", required=True),
            _pair("--band", "band", "constant-phase band (default wc/100, 100 wc)", ("WB", "WH")),
            _Opt("--nb", "nb", "integral order below wb (default 1)", type=int),
            _Opt("--nf", "nf", "roll-off order above wh (default: plant relative order)", type=int),
            _pair("--gain-range", "gain_range", "plant gain factors for the report", ("LO", "HI")),
        ),
        '"1/((s+1)*(0.1s+1))" --wc 1 --alpha 1.5',
    ),
    "crone3": TuneMethod(
        "crone3",
        "plant-set",
        "third-generation CRONE: complex-order template against a plant set (Book §10.1.3)",
        (
            _wc(),
            _Opt(
                "--mr-db",
                "mr_db",
                "Nichols contour |T| (dB) the nominal loop touches",
                required=True,
            ),
            _pair("--band", "band", "template band (default wc/10, 10 wc)", ("WL", "WH")),
            _Opt("--nl", "nl", "integral order below the band (default 1)", type=int),
            _Opt("--nh", "nh", "roll-off order above the band", type=int),
            _Opt("--b", "b", "fixed imaginary order (default: optimized)"),
        ),
        "plants.json --wc 2 --mr-db 1",
    ),
    "qft": TuneMethod(
        "tune_qft",
        "qft",
        "QFT: least high-frequency gain subject to the bounds of a plant set (Book §10.2)",
        (
            _Opt("--structure", "structure", _STRUCT.format("follc or fopid"), type=str),
            _Opt("--nh", "nh", "roll-off order (default 2)", type=positive_int),
            _Opt("--method", "method", "differential_evolution, dual_annealing or shgo", type=str),
            _Opt("--maxiter", "maxiter", "optimizer iterations (default 200)", type=positive_int),
            _Opt("--seed", "seed", "random seed (default 0)", type=positive_int),
            _Opt("--x0", "x0", "starting parameters, in the order of the structure", nargs="+"),
        ),
        "problem.json --maxiter 20",
    ),
    "ziegler-nichols": TuneMethod(
        "ziegler_nichols",
        "fopdt",
        "Ziegler-Nichols PI/PID for K e^(-Ls)/(Ts+1) (Book §5.2)",
        (
            _Opt("--structure", "structure", _STRUCT.format("pi or pid"), type=str),
            _Opt("--method", "method", "frequency or step (default frequency)", type=str),
        ),
        "1 0.5 2 --structure pid",
    ),
    "amigo": TuneMethod(
        "amigo",
        "fopdt",
        "AMIGO PI/PID rules for K e^(-Ls)/(Ts+1) (Book §5.2)",
        (_Opt("--structure", "structure", _STRUCT.format("pi or pid"), type=str),),
        '"exp(-0.5s)/(2s+1)"',
    ),
}

_PLANT_ARGS = {"motion": (("K", "plant gain"), ("tau", "time constant, s"))}


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``tune`` and one sub-command per tuning method."""
    tune = add_command(
        subparsers,
        "tune",
        help="tune a controller with a method of focontrol.design",
        description="Tune a controller for PLANT with METHOD; 'focontrol tune METHOD --help' "
        "lists the method's options.",
        examples="\n".join(f"focontrol tune {n} {m.example}" for n, m in METHODS.items()),
    )
    methods = tune.add_subparsers(dest="tune_method", required=True, metavar="METHOD")
    for name, m in METHODS.items():
        p = add_command(
            methods,
            name,
            help=m.help,
            description=f"{m.help}: focontrol.{m.function}.",
            examples=f"focontrol tune {name} {m.example}\n"
            f"focontrol tune {name} {m.example} --json --save controller.json",
        )
        if m.plant == "model":
            p.add_argument("plant", metavar="PLANT", help="plant model (string or JSON file)")
        elif m.plant == "plant-set":
            p.add_argument(
                "plant",
                metavar="PLANTS",
                help='JSON file {"model": "{k}/((s+1)*(s/{p}+1))", "intervals": {"k": [0.5, '
                '2], "p": [3, 20]}, "nominal": {...}, "n_grid": 3}',
            )
        elif m.plant == "qft":
            p.add_argument(
                "plant",
                metavar="PROBLEM",
                help='JSON file {"model": "{k}*exp(-5s)/({tau}s+1)", "intervals": {"k": [2, '
                '9.8], ...}, "nominal": {...}, "n_grid": 3, "specs": {"omega": [...], "wc": ..., '
                '"pm": ..., "noise": [W, A], "disturbance": [W, B], "stability": M}}',
            )
        elif m.plant == "fopdt":
            p.add_argument(
                "plant",
                nargs="+",
                metavar="PLANT",
                help="the FOPDT plant K exp(-Ls)/(Ts+1) as a model (string or JSON file), "
                "or its parameters K L T (gain, dead time in s, time constant in s)",
            )
        for arg, help_ in _PLANT_ARGS.get(m.plant, ()):
            p.add_argument(arg, type=number, help=help_)
        for o in m.options:
            kw: dict[str, Any] = {"dest": o.kwarg, "help": o.help, "default": argparse.SUPPRESS}
            if o.action is not None:
                kw["action"] = o.action
            else:
                kw.update(type=o.type, nargs=o.nargs, metavar=o.metavar, required=o.required)
            p.add_argument(o.flag, **kw)
        p.add_argument("--save", metavar="FILE", help="write the controller as JSON (FOTF.to_dict)")
        p.set_defaults(func=run, tune=m)
    return tune


def _kwargs(m: TuneMethod, args: argparse.Namespace) -> dict[str, Any]:
    kw: dict[str, Any] = {}
    for o in m.options:
        if hasattr(args, o.kwarg):
            v = getattr(args, o.kwarg)
            kw[o.kwarg] = tuple(v) if isinstance(v, list) and o.nargs == 2 else v
    return kw


def _fopdt(words: list[str]) -> list[Any]:
    """[model] for one word, [K, L, T] for three numbers."""
    if len(words) == 1:
        return [load_model(words[0], "PLANT")]
    if len(words) != 3:
        raise CLIError(
            f"PLANT must be one model or the three numbers K L T, got {len(words)} words"
        )
    try:
        return [number(w) for w in words]
    except argparse.ArgumentTypeError as exc:
        raise CLIError(f"K L T: {exc}") from exc


def _qft_problem(path: str, specs: bool = True) -> list[Any]:
    """[PlantSet, QFTSpecs] (or [PlantSet]) from the JSON problem file of ``tune qft``."""
    from .. import design
    from ..lti import fotf

    try:
        data = json.loads(Path(path).read_text())
        model = str(data["model"])
        ps = design.uncertain_plant(
            lambda **v: fotf(model.format(**v)),
            data["intervals"],
            nominal=data.get("nominal"),
            n_grid=int(data.get("n_grid", 3)),
        )
        out: list[Any] = [ps]
        if specs:
            out.append(design.QFTSpecs(**data["specs"]))
    except OSError as exc:
        raise CLIError(f"PROBLEM: cannot read {path!r}: {exc.strerror or exc}") from exc
    except (KeyError, TypeError, ValueError) as exc:
        raise CLIError(f"PROBLEM: {exc}") from exc
    return out


def _text(name: str, res: Any) -> str:
    lines = [
        f"method      {name}",
        f"controller  {res.controller!r}",
        f"params      {format_mapping(res.params)}",
        f"achieved    {format_mapping(res.achieved)}",
        f"success     {res.success}",
        f"message     {res.message}",
    ]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Call the tuning function and print its TuningResult."""
    from .. import design

    m: TuneMethod = args.tune
    fn = getattr(design, m.function)
    kw = _kwargs(m, args)
    plant = None
    if m.plant == "model":
        plant = load_model(args.plant, "PLANT")
        head: list[Any] = [plant]
    elif m.plant == "fopdt":
        head = _fopdt(args.plant)
        plant = head[0] if len(head) == 1 else None
    elif m.plant == "qft":
        head = _qft_problem(args.plant)
    elif m.plant == "plant-set":
        head = _qft_problem(args.plant, specs=False)
    else:
        head = [getattr(args, a) for a, _ in _PLANT_ARGS[m.plant]]
    if m.function == "tune_optimal":
        res = _optimal(fn, head, kw, args)
    else:
        with (
            Progress(args, total=None, desc=f"tune {args.tune_method}", delay=0.5) as bar,
            bar.busy(),
        ):
            res = fn(*head, **kw)
    if args.save:
        try:
            Path(args.save).write_text(json.dumps(jsonable(res.controller.to_dict()), indent=1))
        except OSError as exc:
            raise CLIError(f"--save: cannot write {args.save!r}: {exc.strerror or exc}") from exc
    if args.json:
        data: dict[str, Any] = {"command": "tune", "method": args.tune_method}
        data["function"] = m.function
        if plant is not None:
            data["plant"] = model_json(plant)
        data.update(
            params=res.params,
            achieved=res.achieved,
            success=res.success,
            message=res.message,
            controller=model_json(res.controller),
        )
        emit(data)
    else:
        print(_text(args.tune_method, res))
    return 0


def _optimal(fn: Any, head: list[Any], kw: dict[str, Any], args: argparse.Namespace) -> Any:
    total = kw.get("maxfev")
    with Progress(args, total=total, desc="tune optimal", unit="eval", counter=True) as bar:

        def callback(p: Any) -> None:
            bar.update()
            bar.stage(f"best {p.best_cost:.4g}")

        return fn(*head, callback=callback, **kw)
