"""The design layer (issue 15): every reported sensitivity is the derivative of the optimum with
respect to its limit (against re-solves with the limit moved both ways), the bands of the
separation margin are all searched, and trade-off fronts end at the single-objective optima."""
import dataclasses

import numpy as np
import pytest

import rotor_opt as ro
from rotor_opt.catalog import confined_rigid_rotor
from rotor_opt.design import optimize, trade_off_front
from rotor_opt.specs import DesignSpec, DesignVariable

# Central differences with the limit moved by +-1 %: the error is O(h^2) times the curvature of
# the optimum in the limit (measured 1e-5 to 6e-4 here); the acceptance is 1e-3.
STEP = 0.01
TOLERANCE = 1e-3


def paper():
    return ro.load_problem(ro.shipped_problem("paper_rotor.toml"))


def motor():
    return ro.load_problem(ro.shipped_problem("motor_rotor.toml"))


def catalog():
    return ro.problem_from_dict(confined_rigid_rotor(length=0.1, diameter=0.02,
                                                     clearance=2.5e-4, stiffening=1.0))


def catalog_spec():
    both = tuple(f"support{i}.stiffness" for i in (1, 2))
    damping = tuple(f"support{i}.damping" for i in (1, 2))
    return DesignSpec(variables=(DesignVariable("stiffness", both, 2e4, 5e5, si_unit="N/m"),
                                 DesignVariable("damping", damping, 1.0, 10.0,
                                                si_unit="N*s/m")),
                      objective="maximize_onset_speed", operating_speed=ro.rad_s(12000),
                      speed_range=(0.0, ro.rad_s(300000), 31), separation_margin=0.15)


def with_limit(spec, field, value):
    """The spec with a limit (a DesignSpec field) or a bound ('variable.lower/upper') set."""
    name, _, end = field.partition(".")
    if end:
        variables = tuple(dataclasses.replace(v, **{end: value}) if v.name == name else v
                          for v in spec.variables)
        return dataclasses.replace(spec, variables=variables)
    return dataclasses.replace(spec, **{field: value})


def limit_value(spec, field):
    name, _, end = field.partition(".")
    if end:
        return getattr(next(v for v in spec.variables if v.name == name), end)
    return getattr(spec, field)


CASES = {
    # problem, spec change, limit field, active-constraint name, optimize options
    "gap temperature": (paper, {}, "max_gap_temperature", "max_gap_temperature", {}),
    "onset speed": (paper, dict(objective="minimize_gap_temperature", max_gap_temperature=None,
                                min_onset_speed=ro.rad_s(280000)),
                    "min_onset_speed", "min_onset_speed", {}),
    "power loss": (paper, dict(objective="minimize_gap_temperature", max_gap_temperature=None,
                               max_power_loss=41.0), "max_power_loss", "max_power_loss", {}),
    "log dec": (motor, {}, "min_log_dec", "min_log_dec", {}),
    "separation margin": (catalog, None, "separation_margin", "separation_margin (critical 0)",
                          dict(coupling="isothermal", bands=False)),
    "upper bound": (paper, {}, "support_damping.upper", "support_damping upper bound", {}),
    "clearance bound": (motor, {}, "clearance.upper", "clearance upper bound", {}),
}


@pytest.mark.parametrize("case", list(CASES))
def test_sensitivity_equals_the_re_solves(case):
    """d(optimum) / d(limit) as reported (envelope theorem: the limit row's multiplier times
    d g / d limit at the optimum, in the objective's unit per limit unit) against the central
    difference of the optima re-solved with the limit moved by +-1 %."""
    make, change, field, name, options = CASES[case]
    problem = make()
    spec = catalog_spec() if change is None else dataclasses.replace(
        problem.extra["design"], **change)
    result = optimize(problem, spec, **options)
    active = {a.name: a for a in result.active_constraints}
    assert name in active, list(active)
    value = limit_value(spec, field)
    scale = 100 if field == "separation_margin" else 1  # reported per % of margin
    h = STEP * value
    plus = optimize(problem, with_limit(spec, field, value + h), **options).objective
    minus = optimize(problem, with_limit(spec, field, value - h), **options).objective
    central = (plus - minus) / (2 * h * scale)
    assert active[name].sensitivity == pytest.approx(central, rel=TOLERANCE)


@pytest.fixture(scope="module")
def motor_optimum():
    problem = motor()
    return optimize(problem, problem.extra["design"])


@pytest.mark.parametrize("start", range(1, 5))
def test_the_motor_rotor_bands_are_all_found_from_every_start(start, motor_optimum):
    """The motor rotor's separation margin splits the design space into bands (its two critical
    speeds below, or the first below and the second above the operating speed). From the file's
    start and four random ones the optimizer solves every band and returns the better one: the
    same design each time (to IPOPT's tolerance), not the 30 % worse band."""
    problem = motor()
    spec = problem.extra["design"]
    rng = np.random.default_rng(start)
    initial = [rng.uniform(v.lower, v.upper) for v in spec.variables]
    result = optimize(problem, spec, initial=initial)
    reference = motor_optimum
    for band in (result, reference):
        solved = [b for b in band.bands if isinstance(b.get("objective"), float)]
        assert len(solved) >= 2 and band.verified
    assert result.verified
    assert result.objective == pytest.approx(reference.objective, rel=1e-6)
    solved = [b for b in result.bands if isinstance(b.get("objective"), float)]
    assert len(solved) >= 2
    assert result.objective >= max(b["objective"] for b in solved) * (1 - 1e-9)


def test_front_of_ten_points_ends_at_the_single_objective_optima():
    """Onset speed against gap temperature on the paper rotor (cooling and support damping
    designed): ten points from the onset-speed optimum to the temperature optimum, the onset
    falling and the temperature falling along it, the temperature limit active inside, the
    ends equal to the separate single-objective optima (to IPOPT's tolerance)."""
    problem = paper()
    spec = problem.extra["design"]
    front = trade_off_front(problem, ("onset_speed", "gap_temperature"), 10)
    points = [pt for pt in front.points if "values" in pt]
    assert len(points) == 10
    onset = np.array([pt["values"]["onset_speed"] for pt in points])
    temperature = np.array([pt["values"]["gap_temperature"] for pt in points])
    assert np.all(np.diff(onset) < 0) and np.all(np.diff(temperature) < 0)
    assert all("max_gap_temperature" in pt["active_constraints"] for pt in points[1:])
    free = dataclasses.replace(spec, max_gap_temperature=None)
    best_onset = optimize(problem, free, bands=False)
    coolest = optimize(problem, dataclasses.replace(free, objective="minimize_gap_temperature"),
                       bands=False)
    assert onset[0] == pytest.approx(best_onset.objective, rel=1e-6)
    assert temperature[-1] == pytest.approx(coolest.objective, rel=1e-5)
    assert all(pt["verified"] for pt in points)
    assert front.conflicting


def test_front_of_objectives_that_do_not_conflict_is_one_design():
    """The motor rotor's power loss depends on the clearance alone and is least at the largest
    clearance, where the stable range is largest too: the onset-speed optimum is also the
    loss optimum (to IPOPT's tolerance), so the front is that one design, said so, not ten
    copies of it."""
    front = trade_off_front(motor(), ("onset_speed", "power_loss"), 10)
    assert not front.conflicting and len(front.points) == 1
    point = front.points[0]
    assert point["values"]["power_loss"] == pytest.approx(
        front.optimum_b["values"]["power_loss"], rel=1e-6)
    assert "clearance upper bound" in point["active_constraints"]
