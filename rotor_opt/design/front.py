"""Trade-off fronts of two design quantities by the epsilon-constraint method (rotor_opt.design).

For quantities (A, B): the single-objective optima of A and of B (each with the spec's other
limits, B's own limit removed) are the ends; between them B's limit is stepped from its value
at A's optimum to its optimum, and A is optimised under each limit, warm-started from the
previous point. Every point is an `optimize` result (re-checked, restarted on a mode switch),
in the band of critical-speed sides of the start (the bands are not enumerated along a front).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..errors import ProblemError
from .core import optimize
from .result import InfeasibleDesign

# quantity -> (objective, limit field of DesignSpec, sense (+1 maximise), unit, value of a
# DesignResult from its re-checks)
FRONT_QUANTITIES = {
    "onset_speed": ("maximize_onset_speed", "min_onset_speed", 1, "rpm"),
    "power_loss": ("minimize_power_loss", "max_power_loss", -1, "W"),
    "gap_temperature": ("minimize_gap_temperature", "max_gap_temperature", -1, "K"),
    "log_dec": ("maximize_log_dec", "min_log_dec", 1, ""),
}
_CHECK_KEYS = {"onset_speed": "onset_speed_rpm_bisection", "power_loss": "power_loss_W",
               "gap_temperature": "gap_temperature_K",
               "log_dec": "min_log_dec_at_operating_speed"}
# The last limit is the B optimum relaxed by this (relative): the limit at the optimum itself is
# met only to IPOPT's tolerance.
END_RELAXATION = 1e-6


@dataclass(frozen=True)
class FrontResult:
    """A trade-off front: per point the two quantities, the variables, the active limits and
    whether the point passed its re-checks; the two single-objective optima."""
    quantities: tuple  # (A, B), FRONT_QUANTITIES keys
    units: tuple
    points: tuple  # dicts: values {A, B}, limit, variables, active_constraints, verified
    optimum_a: dict
    optimum_b: dict
    # False where A's optimum is also optimal in B (to END_RELAXATION): no trade-off, one point
    conflicting: bool = True

    def as_dict(self):
        """Plain data for JSON (`front`: one entry per point)."""
        return {"quantities": list(self.quantities), "units": list(self.units),
                "conflicting": self.conflicting, "front": list(self.points),
                "optimum": {self.quantities[0]: self.optimum_a,
                            self.quantities[1]: self.optimum_b}}

    def plot(self, **options):
        """The front with its active limits marked (rotor_opt.plots.plot_front)."""
        from ..plots import plot_front

        return plot_front(self, **options)


def quantity_value(result, quantity, spec):
    """The value of `quantity` at a design result (its objective, else its re-check)."""
    if FRONT_QUANTITIES[quantity][0] == spec.objective:
        return float(result.objective)
    value = result.checks.get(_CHECK_KEYS[quantity])
    if value is None and quantity == "onset_speed":
        raise ProblemError("", "design.speed_range", "no onset speed in the re-check range at a "
                           "front point: widen design.speed_range")
    return float(value)


def trade_off_front(problem, quantities=("onset_speed", "power_loss"), points=10, spec=None,
                    coupling=None, fluid_forces=None):
    """The front of `quantities` (two FRONT_QUANTITIES keys, A optimised, B's limit stepped)
    with `points` points (at least 2: the ends are A's optimum and the A-optimum at B's
    optimum). Infeasible limits along the way are left out and said so in the point."""
    spec = spec or problem.extra.get("design")
    if spec is None:
        raise ProblemError(problem.source, "design", "the problem has no [design] table")
    a, b = quantities
    for q in quantities:
        if q not in FRONT_QUANTITIES:
            raise ProblemError(problem.source, "--front", f"unknown quantity {q!r}; allowed: "
                               + ", ".join(FRONT_QUANTITIES))
    if a == b or points < 2:
        raise ProblemError(problem.source, "--front", "two different quantities, 2+ points")
    objective_a, _, _, unit_a = FRONT_QUANTITIES[a]
    objective_b, limit_b, sense_b, unit_b = FRONT_QUANTITIES[b]
    free = dataclasses.replace(spec, **{limit_b: None})
    spec_a = dataclasses.replace(free, objective=objective_a)
    spec_b = dataclasses.replace(free, objective=objective_b)
    kwargs = dict(coupling=coupling, fluid_forces=fluid_forces, bands=False)
    best_a = optimize(problem, spec_a, **kwargs)
    best_b = optimize(problem, spec_b, **kwargs)
    b_at_a, b_best = quantity_value(best_a, b, spec_a), quantity_value(best_b, b, spec_b)
    end = b_best * (1 - sense_b * END_RELAXATION)
    # B at A's optimum as good as B's own optimum (within the relaxation): the objectives do
    # not conflict (e.g. the loss depends on the clearance alone, and the stable range is
    # largest at the largest clearance too); the front is that one design.
    conflicting = sense_b * (b_best - b_at_a) > END_RELAXATION * abs(b_best)
    limits = np.linspace(b_at_a, end, points) if conflicting else [b_at_a]
    front, initial = [], list(best_a.variables.values())
    for k, limit in enumerate(limits):
        if k == 0:
            result = best_a
        else:
            try:
                result = optimize(problem, dataclasses.replace(spec_a, **{limit_b: float(
                    limit)}), initial=initial, **kwargs)
            except InfeasibleDesign as exc:
                front.append({"limit": float(limit), "status": "infeasible",
                              "reason": str(exc)})
                continue
        initial = list(result.variables.values())
        front.append({"limit": float(limit), "status": result.status,
                      "values": {a: quantity_value(result, a, spec_a),
                                 b: quantity_value(result, b, spec_a)},
                      "variables": result.variables, "verified": result.verified,
                      "active_constraints": [c.name for c in result.active_constraints]})
    # The ends: A's optimum (the first point) and B's optimum, where A is the last point's (A
    # optimised at B's optimal value: unique where B's optimum is not).
    optimum_a = {"values": dict(front[0]["values"]), "variables": best_a.variables}
    last = next((pt for pt in reversed(front) if "values" in pt), None)
    optimum_b = {"values": {b: b_best, a: None if last is None else last["values"][a]},
                 "variables": best_b.variables}
    return FrontResult(quantities=(a, b), units=(unit_a, unit_b), points=tuple(front),
                       optimum_a=optimum_a, optimum_b=optimum_b, conflicting=conflicting)
