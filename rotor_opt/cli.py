"""Command-line interface `rotor-opt`. Speeds on the command line are in rpm.

Every subcommand prints a readable table, or JSON with --json. Bad input ends with a one-line
message and exit status 2, a solver that does not converge with exit status 3; no traceback.
"""
from __future__ import annotations

import argparse
import json
import math
import sys

import numpy as np

EXIT_INPUT, EXIT_SOLVER, EXIT_INFEASIBLE = 2, 3, 4

class InputError(Exception):
    pass


def parse_speeds(text):
    """'START:STOP:COUNT' in rpm -> numpy array of rad/s."""
    parts = text.split(":")
    try:
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
        if len(parts) != 3:
            raise ValueError
    except (ValueError, IndexError):
        raise InputError(f"--speeds: expected START:STOP:COUNT in rpm (e.g. 0:100000:51), "
                         f"got {text!r}") from None
    if count < 2 or start < 0 or stop <= start:
        raise InputError(f"--speeds: needs 0 <= START < STOP and COUNT >= 2, got {text!r}")
    return np.linspace(start, stop, count) * math.pi / 30


def speeds_or_default(args, problem, default=None):
    """--speeds, else the file's analysis.speeds, else `default` ('START:STOP:COUNT' rpm)."""
    if args.speeds:
        return parse_speeds(args.speeds)
    if problem.analysis.speeds is not None:
        start, stop, count = problem.analysis.speeds
        return np.linspace(start, stop, count)
    if default is not None:
        return parse_speeds(default)
    raise InputError(f"{problem.source}: no --speeds given and no analysis.speeds in the file")


def _dump(data):
    print(json.dumps(data, indent=2, allow_nan=False, default=_jsonable))


def _jsonable(value):
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(type(value).__name__)


def _load(args):
    from . import build_model, load_problem

    problem = load_problem(args.problem)
    coupling = getattr(args, "coupling", None)
    forces = getattr(args, "fluid_forces", None)
    return problem, build_model(problem, coupling=coupling, fluid_forces=forces)


def _gap_summary(model, speed):
    """Gap state dict for JSON (None for a dry model), and a one-line text summary."""
    state = model.gap_state(speed)
    if state is None:
        return None, None
    from .flow import flow_regime

    state["regime"] = flow_regime(state["reynolds"], state["taylor"])
    text = (f"gap: {state['gap_temperature']:.1f} K, friction loss {state['power_loss']:.2f} W, "
            f"Re {state['reynolds']:.0f}, Ta {state['taylor']:.3g} ({state['regime']}), "
            f"f {state['friction_coefficient']:.4g}, air {state['air_density']:.4f} kg/m^3")
    return state, text


def run_modes(args):
    from . import modal_analysis, plot_mode_shapes
    from .plots import save
    from .units import rpm

    problem, model = _load(args)
    speed = args.speed * math.pi / 30 if args.speed is not None else problem.analysis.speed
    result = modal_analysis(model, speed)
    modes = result.modes if args.count == 0 else result.modes[:args.count]
    gap, gap_text = _gap_summary(model, speed)
    if args.plot:
        save(plot_mode_shapes(result), args.plot)
    if args.json:
        _dump({"problem": problem.name, "speed_rpm": rpm(speed), "speed_rad_s": speed,
               "coupling": model.coupling, "gap": gap,
               "modes": [m.as_dict(with_shape=args.shapes) for m in modes]})
        return
    print(f"{problem.name}: complex modes at {rpm(speed):.1f} rpm ({speed:.2f} rad/s), "
          f"coupling: {model.coupling}")
    if gap_text:
        print(gap_text)
    print(f"{'#':>3} {'whirl':>8} {'freq rad/s':>12} {'freq Hz':>10} {'decay 1/s':>11} "
          f"{'zeta':>9} {'log dec':>9}")
    for k, m in enumerate(modes, 1):
        log_dec = f"{m.log_dec:9.4f}" if math.isfinite(m.log_dec) else f"{'inf':>9}"
        print(f"{k:>3} {m.whirl:>8} {m.frequency_rad_s:12.2f} {m.frequency_hz:10.2f} "
              f"{m.decay_rate_1_s:11.4f} {m.damping_ratio:9.5f} {log_dec}")


def run_campbell(args):
    from . import campbell, plot_campbell
    from .plots import save
    from .units import rpm

    problem, model = _load(args)
    speeds = speeds_or_default(args, problem)
    result = campbell(model, speeds, n_modes=args.modes, method=args.method)
    if args.plot:
        save(plot_campbell(result, title=f"Campbell diagram: {problem.name}"), args.plot)
    if args.json:
        data = result.as_dict()
        data["speeds_rpm"] = rpm(result.speeds).tolist()
        for c in data["critical_speeds"]:
            c["speed_rpm"] = rpm(c["speed_rad_s"])
        data["problem"] = problem.name
        _dump(_nan_to_none(data))
        return
    print(f"{problem.name}: Campbell diagram, natural frequencies in rad/s")
    header = " ".join(f"{w[0].upper()}{b % args.modes + 1:>8}" for b, w in enumerate(result.whirl))
    print(f"{'rpm':>10} {header}")
    for s, w in enumerate(result.speeds):
        row = " ".join(f"{f:9.1f}" for f in result.frequencies[s])
        print(f"{rpm(w):10.0f} {row}")
    estimate = f", relative error estimate {result.error_estimate:.1e}" \
        if result.method == "reduced" else ""
    print(f"method: {result.method}{estimate}")
    print("critical speeds (1X crossings):")
    for c in result.critical_speeds:
        print(f"  {rpm(c.speed_rad_s):10.1f} rpm  {c.speed_rad_s:10.2f} rad/s  {c.whirl}")
    if not result.critical_speeds:
        print("  none in the speed range")


def _nan_to_none(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, list):
        return [_nan_to_none(v) for v in value]
    if isinstance(value, dict):
        return {k: _nan_to_none(v) for k, v in value.items()}
    return value


def run_unbalance(args):
    from . import plot_unbalance, unbalance_response
    from .plots import save
    from .units import rpm

    problem, model = _load(args)
    if not problem.unbalances:
        raise InputError(f"{problem.source}: unbalance: the problem has no [[unbalance]] entry")
    speeds = speeds_or_default(args, problem)
    result = unbalance_response(model, speeds)
    if args.plot:
        save(plot_unbalance(result), args.plot)
    if args.json:
        data = result.as_dict()
        data["speeds_rpm"] = rpm(result.speeds).tolist()
        data["problem"] = problem.name
        _dump(data)
        return
    print(f"{problem.name}: unbalance response (amplitude um / phase deg)")
    print(f"{'rpm':>10} " + " ".join(f"{'z=' + format(1e3 * z, '.1f') + 'mm':>22}"
                                     for z in result.positions))
    for s, w in enumerate(result.speeds):
        cells = " ".join(f"{1e6 * a:12.4f} {math.degrees(p):9.2f}"
                         for a, p in zip(result.amplitude[s], result.phase[s]))
        print(f"{rpm(w):10.0f} {cells}")


def run_steady(args):
    from .plots import plot_steady_sweep, save
    from .units import rpm

    problem, model = _load(args)
    if model.gap_function is None:
        raise InputError(f"{problem.source}: confinement: the problem has no [[confinement]], "
                         "so there is no gap state to solve")
    if args.speeds:
        speeds = parse_speeds(args.speeds)
    else:
        speeds = np.array([args.speed * math.pi / 30 if args.speed is not None
                           else problem.analysis.speed])
    states = []
    for w in speeds:
        state, _ = _gap_summary(model, w)
        state.update(speed_rpm=rpm(w), speed_rad_s=float(w), gap_temperature_K=
                     state["gap_temperature"], power_loss_W=state["power_loss"])
        states.append(state)
    if args.plot:
        save(plot_steady_sweep(speeds, states, title=problem.name), args.plot)
    if args.json:
        _dump(states[0] if len(states) == 1 and not args.speeds else {"states": states})
        return
    print(f"{problem.name}: coupled steady state of the gap ({model.coupling})")
    print(f"{'rpm':>10} {'T_gap K':>9} {'P W':>9} {'Re':>9} {'Ta':>10} {'regime':>14} "
          f"{'f':>9} {'rho':>8} {'mu Pa s':>10}")
    for st in states:
        print(f"{st['speed_rpm']:10.0f} {st['gap_temperature']:9.2f} {st['power_loss']:9.3f} "
              f"{st['reynolds']:9.1f} {st['taylor']:10.4g} {st['regime']:>14} "
              f"{st['friction_coefficient']:9.5f} {st['air_density']:8.4f} "
              f"{st['air_viscosity']:10.4e}")


def _coupling_options(parser):
    parser.add_argument("--coupling", choices=("thermal", "isothermal", "dry"),
                        help="fluid/thermal coupling (default: thermal when the problem has a "
                             "confinement, else dry)")
    parser.add_argument("--fluid-forces", choices=("derived", "restored", "printed"),
                        help="fluid-force variant (default: the confinement's 'forces')")


def build_parser():
    parser = argparse.ArgumentParser(
        prog="rotor-opt", description="Coupled rotordynamic, fluid and thermal analysis of "
        "high-speed micro rotors. Speeds on the command line are in rpm.")
    sub = parser.add_subparsers(dest="command", required=True)

    modes = sub.add_parser("modes", help="complex natural frequencies and modes at a speed")
    modes.add_argument("problem")
    modes.add_argument("--speed", type=float, help="rpm (default: analysis.speed of the file)")
    modes.add_argument("--count", type=int, default=20, help="modes listed (0: all)")
    modes.add_argument("--shapes", action="store_true", help="include mode shapes in JSON")
    modes.add_argument("--plot", help="write a mode-shape figure (PNG)")
    modes.add_argument("--json", action="store_true")
    modes.set_defaults(run=run_modes)

    camp = sub.add_parser("campbell", help="Campbell diagram and critical speeds")
    camp.add_argument("problem")
    camp.add_argument("--speeds", help="START:STOP:COUNT in rpm")
    camp.add_argument("--modes", type=int, default=4, help="branches per whirl direction")
    camp.add_argument("--method", choices=("auto", "reduced", "dense"), default="auto",
                      help="reduced basis with continuation (verified; auto falls back to "
                           "dense) or a full eigen solve per speed")
    camp.add_argument("--plot", help="write the Campbell diagram (PNG)")
    camp.add_argument("--json", action="store_true")
    camp.set_defaults(run=run_campbell)

    unb = sub.add_parser("unbalance", help="unbalance response (Bode)")
    unb.add_argument("problem")
    unb.add_argument("--speeds", help="START:STOP:COUNT in rpm")
    unb.add_argument("--plot", help="write the Bode plot (PNG)")
    unb.add_argument("--json", action="store_true")
    unb.set_defaults(run=run_unbalance)

    steady = sub.add_parser("steady", help="coupled thermal-fluid state of the gap")
    steady.add_argument("problem")
    steady.add_argument("--speed", type=float, help="rpm (default: analysis.speed)")
    steady.add_argument("--speeds", help="START:STOP:COUNT in rpm: a sweep")
    steady.add_argument("--plot", help="write gap temperature and power loss vs speed (PNG)")
    steady.add_argument("--json", action="store_true")
    steady.set_defaults(run=run_steady)

    for command in (modes, camp, unb, steady):
        _coupling_options(command)
    _register_layers(sub)
    return parser


def main(argv=None):
    from .errors import ConvergenceError, ProblemError, RotorOptError

    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        args.run(args)
    except (ProblemError, InputError) as exc:
        print(f"rotor-opt: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except ConvergenceError as exc:
        print(f"rotor-opt: solver error: {exc}", file=sys.stderr)
        return EXIT_SOLVER
    except RotorOptError as exc:  # e.g. an infeasible design
        print(f"rotor-opt: {exc}", file=sys.stderr)
        return EXIT_INFEASIBLE
    except BrokenPipeError:
        return 0
    return 0


# Modules that add subcommands (paper reproduction, stability, design), each with a function
# `add_subcommands(subparsers)`. Imported lazily, only when the parser is built.
LAYERS = ("rotor_opt.paper", "rotor_opt.stability_cli", "rotor_opt.design", "rotor_opt.codegen",
          "rotor_opt.sweep")


def _register_layers(subparsers):
    import importlib

    for name in LAYERS:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name != name:
                raise
            continue
        module.add_subcommands(subparsers)


if __name__ == "__main__":
    sys.exit(main())
