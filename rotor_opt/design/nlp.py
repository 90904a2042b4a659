"""One IPOPT solve of the full-space design NLP (rotor_opt.design): the variable and eigen
blocks of a state, the objective, the limits and their sensitivities."""
from __future__ import annotations

import math
import time

import casadi as ca
import numpy as np

from ..errors import ConvergenceError, ProblemError
from ..units import rpm
from .blocks import Blocks, eigen_block
from .result import RUN_UP_HESSIAN
from .robust import eigen_sigmas, gap_quantile, tolerance_parameters
from .result import (ACTIVE_TOLERANCE, IPOPT_OPTIONS, ActiveConstraint, DesignResult,
                     InfeasibleDesign)


def solve_nlp(problem, model, spec, start, state, log, clock):
    """One IPOPT solve of the design NLP from `start` with the eigen blocks of `state`:
    (DesignResult without re-checks, the tracked eigenpairs at the optimum by block). Adds the
    seconds spent building the NLP and in IPOPT to clock["build"], clock["ipopt"]."""
    mark = time.perf_counter()
    lower = np.array([v.lower for v in spec.variables])
    upper = np.array([v.upper for v in spec.variables])
    count = len(spec.variables)  # the model's first parameters; tolerances held after them
    blocks = Blocks()
    span = upper - lower
    d_scaled = blocks.variable("design", count, (start[:count] - lower), span, 0.0, span)
    # blocks.variable scales by `span`, so its bounds are given in scaled units: [0, 1].
    blocks.lbx[0], blocks.ubx[0] = np.zeros(count), np.ones(count)
    p = ca.vertcat(ca.DM(lower) + d_scaled, ca.DM(start[count:]))
    operating = spec.operating_speed
    # [design.robust]: every quantity taken at mean -/+ k sigma (first order, design.robust)
    tolerances = tolerance_parameters(model, spec)
    k_sigma = spec.robust.k if spec.robust is not None else 0.0

    robust_terms = {}  # quantity -> (nominal, sigma) expressions, reported at the optimum

    def gap_value(gap, name, sign):
        if not tolerances:
            return gap[name]
        quantile, mean, sigma = gap_quantile(model, operating, name, p, tolerances, k_sigma,
                                             sign)
        robust_terms[name] = (gap[name], sigma, mean, quantile)
        return quantile

    def eigen_sigma(block, key):
        if not tolerances:
            return 0
        sigma = eigen_sigmas(model, blocks.internals[block], p, tolerances)[key]
        internals = blocks.internals[block]
        nominal = internals["w"] if key == "speed" else \
            -2 * math.pi * internals["re"] / ca.fabs(internals["im"])
        robust = nominal - k_sigma * sigma
        robust_terms[f"{block} {'onset speed' if key == 'speed' else 'log dec'}"] = (
            nominal, sigma, nominal, robust)
        return k_sigma * sigma

    objective_name, objective = None, None
    nominal_onsets, onset_speeds, onset_speed = [], [], None
    for k, (eigenvalue, vector, speed) in enumerate(state.get("onsets", ())):
        nominal_onsets.append(eigen_block(model, blocks, f"onset{k}", p, eigenvalue, vector,
                                          speed, free_speed=True, imposed_real=0)[2])
        onset_speeds.append(nominal_onsets[-1] - eigen_sigma(f"onset{k}", "speed"))
    if onset_speeds:
        reference = min(speed for _, _, speed in state["onsets"])
        onset_speed = onset_speeds[0]
    if len(onset_speeds) > 1:
        # Several modes tracked (after a mode switch): the onset is the lowest of theirs, as
        # an epigraph variable below each one (rows named 'epigraph': not limits).
        onset_speed = blocks.variable("onset_lowest", 1, [reference], reference, lower=0.0)
        for k, speed in enumerate(onset_speeds):
            blocks.at_most_zero(f"onset{k} epigraph", (onset_speed - speed) / reference)
    # the least-stable modes at the operating speed: (Re, Im of lambda, sign of Im0, |Im0|)
    operating_modes = []
    for k, (eigenvalue, vector, _) in enumerate(state.get("operating_modes", ())):
        re, im, _ = eigen_block(model, blocks, f"operating{k}", p, eigenvalue, vector,
                                operating)
        operating_modes.append((re, im, 1.0 if eigenvalue.imag >= 0 else -1.0,
                                abs(eigenvalue.imag), eigen_sigma(f"operating{k}", "log_dec")))
    if spec.objective == "maximize_onset_speed":
        objective_name = "onset speed [rpm]"
        objective = -onset_speed / reference
        report = lambda f: -rpm(f * reference)  # noqa: E731
    elif spec.objective == "maximize_log_dec":
        # the least log dec of the tracked modes, as an epigraph variable t: per mode
        # t |Im| + 2 pi Re <= 0 (scaled by |Im0|), i.e. t <= -2 pi Re / |Im|
        start_log_dec = min(-2 * math.pi * v.real / abs(v.imag)
                            for v, _, _ in state["operating_modes"])
        lowest = blocks.variable("log_dec_lowest", 1, [start_log_dec], 1.0)
        for k, (re, im, sign, scale, spread) in enumerate(operating_modes):
            blocks.at_most_zero(f"log dec epigraph (mode {k})",
                                ((lowest + spread) * sign * im + 2 * math.pi * re) / scale)
        objective_name = "least log dec at the operating speed"
        objective = -lowest
        report = lambda f: -f  # noqa: E731
    else:
        gap = model.gap_function(speed=operating, p=p)
        initial_gap = model.gap_state(operating, start)
        name = "power_loss" if spec.objective == "minimize_power_loss" else "gap_temperature"
        value0 = float(initial_gap[name])
        objective_name = ("power loss at the operating speed [W]" if name == "power_loss"
                          else "gap temperature at the operating speed [K]")
        objective = gap_value(gap, name, 1) / value0
        report = lambda f: f * value0  # noqa: E731

    limits = []  # (name, limit, unit, d(g_scaled)/d(limit) at the limit)
    if spec.max_gap_temperature is not None or spec.max_power_loss is not None:
        if model.gap_function is None:
            raise ProblemError(problem.source, "design.constraints",
                               "gap limits need a [[confinement]] and a fluid coupling")
        gap = model.gap_function(speed=operating, p=p)
        if spec.max_gap_temperature is not None:
            t_max = spec.max_gap_temperature
            blocks.at_most_zero("max_gap_temperature",
                                (gap_value(gap, "gap_temperature", 1) - t_max) / t_max)
            limits.append(("max_gap_temperature", t_max, "K", -1 / t_max))
        if spec.max_power_loss is not None:
            p_max = spec.max_power_loss
            blocks.at_most_zero("max_power_loss",
                                (gap_value(gap, "power_loss", 1) - p_max) / p_max)
            limits.append(("max_power_loss", p_max, "W", -1 / p_max))
    if spec.min_onset_speed is not None:
        w_min = spec.min_onset_speed
        if spec.objective != "maximize_onset_speed" and len(onset_speeds) > 1:
            onset_speed = None  # the epigraph variable is free here: a limit per mode
            for k, speed in enumerate(onset_speeds):
                blocks.at_most_zero(f"min_onset_speed (mode {k})", (w_min - speed) / w_min)
                limits.append((f"min_onset_speed (mode {k})", w_min, "rad/s", 1 / w_min))
        else:
            blocks.at_most_zero("min_onset_speed", (w_min - onset_speed) / w_min)
            limits.append(("min_onset_speed", w_min, "rad/s", 1 / w_min))
    if spec.min_log_dec is not None:
        for k, (re, im, sign, scale, spread) in enumerate(operating_modes):
            # log dec = -2 pi Re / |Im| >= min  <=>  min |Im| + 2 pi Re <= 0 (scaled by |Im0|)
            name = "min_log_dec" if k == 0 else f"min_log_dec (mode {k})"
            blocks.at_most_zero(name, ((spec.min_log_dec + spread) * sign * im
                                       + 2 * math.pi * re) / scale)
            # d g / d min_log_dec = sign Im / |Im0|, at the optimum's Im (not the start's)
            limits.append((name, spec.min_log_dec, "", sign * im / scale))
    run_up = spec.max_run_up_amplitude
    if run_up is not None:
        # the smooth run-up peak through the whole fixed-grid integration (design.run_up),
        # scaled by the limit at the start
        from .run_up import limit_value

        scale = limit_value(model, run_up, start)
        bound = limit_value(model, run_up, p)
        blocks.at_most_zero("max_run_up_amplitude",
                            (state["run_up_peak"].function(p) - bound) / scale)
        if run_up.limit is not None:
            limits.append(("max_run_up_amplitude", run_up.limit, "m", -1 / scale))
        else:  # d g / d fraction = -clearance(p) / scale, at the optimum's clearance
            limits.append(("max_run_up_amplitude (fraction of the clearance)",
                           run_up.clearance_fraction, "", -(bound / run_up.clearance_fraction)
                           / scale))
    margin = spec.separation_margin
    for k, (eigenvalue, vector, speed, side) in enumerate(state.get("criticals", ())):
        re, im, w = eigen_block(model, blocks, f"critical{k}", p, eigenvalue, vector, speed,
                                 free_speed=True)
        blocks.equal(f"critical{k} on 1X", (im - w) / operating)
        if side == "below":
            blocks.at_most_zero(f"separation below (critical {k})",
                                (w - (1 - margin) * operating) / operating)
        else:
            blocks.at_most_zero(f"separation above (critical {k})",
                                ((1 + margin) * operating - w) / operating)
        # g = (w - (1 - m) w_op) / w_op or ((1 + m) w_op - w) / w_op: dg/dm = 1, per %: 0.01
        limits.append((f"separation_margin (critical {k})", margin * 100, "%", 0.01))

    x = ca.vertcat(*blocks.x)
    g = ca.vertcat(*blocks.g)
    nlp = {"x": x, "f": objective, "g": g}
    options = dict(IPOPT_OPTIONS)
    if run_up is not None:
        # second derivatives through thousands of integration steps cost far more than the
        # iterations they save (design.run_up; docs/design.md)
        options["ipopt.hessian_approximation"] = RUN_UP_HESSIAN
    if tolerances:
        # the robust terms hold a symbolic linear solve per eigen block: its second
        # derivatives are left to IPOPT's quasi-Newton approximation
        options["ipopt.hessian_approximation"] = "limited-memory"
    if log is not None:
        options["ipopt.print_level"] = 5
        options["print_time"] = True
    solver = ca.nlpsol("design", "ipopt", nlp, options)
    built = time.perf_counter()
    clock["build"] = clock.get("build", 0.0) + built - mark
    x0 = np.concatenate(blocks.x0)
    arguments = dict(x0=x0, lbx=np.concatenate(blocks.lbx), ubx=np.concatenate(blocks.ubx),
                     lbg=np.concatenate([np.ravel(b) for b in blocks.lbg] + [np.zeros(0)]),
                     ubg=np.concatenate([np.ravel(b) for b in blocks.ubg] + [np.zeros(0)]))
    # Objective at the start (the eigen equations hold there by construction).
    f_initial = float(ca.Function("f0", [x], [objective])(x0))
    solution = solver(**arguments)
    clock["ipopt"] = clock.get("ipopt", 0.0) + time.perf_counter() - built
    stats = solver.stats()
    status = stats["return_status"]
    if status in ("Infeasible_Problem_Detected", "Restoration_Failed") and \
            not is_feasible(solution, arguments):
        violation = row_violation(solution, arguments)
        worst = {}
        for name, value in zip(blocks.names, violation):
            worst[name] = max(worst.get(name, 0.0), float(value))
        g_last = np.array(solution["g"]).ravel()
        limits_at_bound = sorted({n for n, g_value, upper_bound in
                                  zip(blocks.names, g_last, arguments["ubg"])
                                  if upper_bound == 0 and "eigen" not in n and "1X" not in n
                                  and "epigraph" not in n
                                  and g_value > -1e-4})
        violated = [f"{n} (scaled violation {v:.3g})" for n, v in
                    sorted(worst.items(), key=lambda item: -item[1]) if v > 1e-6]
        raise InfeasibleDesign(f"{problem.source}: design: the constraints cannot all be met "
                               f"(IPOPT: {status}); violated at IPOPT's last point: "
                               + "; ".join(violated) + "; limits at their bound there: "
                               + (", ".join(limits_at_bound) or "none"))
    if not stats["success"]:
        raise ConvergenceError(f"design NLP did not converge (IPOPT: {status})",
                               residual=float(np.max(np.abs(row_violation(solution, arguments)))))
    x_opt = np.array(solution["x"]).ravel()
    design = np.concatenate([lower + x_opt[:count] * span, start[count:]])
    lam_g = np.array(solution["lam_g"]).ravel()
    lam_x = np.array(solution["lam_x"]).ravel()
    g_opt = np.array(solution["g"]).ravel()

    active = []
    inequality_rows = [i for i, n in enumerate(blocks.names)
                       if "eigen" not in n and "1X" not in n and "epigraph" not in n]
    for row, (name, limit, unit, dg_dlimit) in zip(inequality_rows, limits):
        if isinstance(dg_dlimit, ca.MX):  # depends on the solution
            dg_dlimit = float(ca.Function("dg", [x], [dg_dlimit])(solution["x"]))
        if abs(g_opt[row]) < ACTIVE_TOLERANCE and abs(lam_g[row]) > 1e-9:
            # Envelope theorem: d f*/d limit = lam * d g / d limit (scaled objective).
            sensitivity = report(lam_g[row] * dg_dlimit)
            active.append(ActiveConstraint(name, limit, unit, sensitivity))
    for k, v in enumerate(spec.variables):
        for bound, value in (("lower", v.lower), ("upper", v.upper)):
            at_bound = abs(x_opt[k] - (0.0 if bound == "lower" else 1.0)) < ACTIVE_TOLERANCE
            if at_bound and abs(lam_x[k]) > 1e-9:
                # d f*/d bound = -lam_x d x_scaled/d bound... in report units per SI unit.
                # Rate of the objective per SI unit of the bound: -lam_x d x_scaled / d bound.
                active.append(ActiveConstraint(f"{v.name} {bound} bound", value,
                                               v.si_unit, report(-lam_x[k] / span[k])))
    kkt = kkt_residual(nlp, solution)
    result = DesignResult(
        status=status, success=bool(stats["success"]),
        variables={v.name: float(design[k]) for k, v in enumerate(spec.variables)},
        initial_variables={v.name: float(start[k]) for k, v in enumerate(spec.variables)},
        objective=report(float(solution["f"])), initial_objective=report(f_initial),
        objective_name=objective_name, active_constraints=tuple(active),
        iterations=int(stats["iter_count"]), kkt_residual=kkt,
        checks_onset=min(float(ca.Function("onset", [x], [w])(solution["x"]))
                         for w in nominal_onsets) if nominal_onsets else None,
        design=design)
    if robust_terms:
        values = {name: [float(ca.Function("q", [x], [term])(solution["x"])) for term in terms]
                  for name, terms in robust_terms.items()}
        result = DesignResult(**{**result.__dict__, "robust": {
            name: {"nominal": nominal, "sigma": sigma, "mean": mean, "robust": robust, "k": k_sigma}
            for name, (nominal, sigma, mean, robust) in values.items()}})
    tracked = {name: blocks.eigenpair(name, solution["x"]) for name in blocks.eigen_names}
    return result, tracked


def row_violation(solution, arguments):
    """Constraint violation of each row of an IPOPT solution (0 where the row holds)."""
    g = np.array(solution["g"]).ravel()
    return np.maximum(0, np.maximum(arguments["lbg"] - g, g - arguments["ubg"]))


def is_feasible(solution, arguments, tolerance=1e-6):
    """Whether every row of an IPOPT solution holds to `tolerance` (scaled)."""
    return bool(np.all(row_violation(solution, arguments) <= tolerance))


def kkt_residual(nlp, solution):
    """|grad f + J^T lam_g + lam_x|_inf at the solution (IPOPT's sign convention)."""
    x, f, g = nlp["x"], nlp["f"], nlp["g"]
    grad = ca.Function("kkt", [x], [ca.gradient(f, x), ca.jacobian(g, x)])
    gf, jg = grad(solution["x"])
    residual = np.array(gf).ravel() + np.array(ca.mtimes(jg.T, solution["lam_g"])).ravel() \
        + np.array(solution["lam_x"]).ravel()
    return float(np.max(np.abs(residual)))

