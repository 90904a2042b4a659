"""Closed-form checks of the structural model: the exact Timoshenko beam, the rigid rotor on
springs with gyroscopic splitting, and the Jeffcott rotor's unbalance response."""
import math

import numpy as np
import pytest

import rotor_opt as ro
from rotor_opt.catalog import jeffcott_rotor, rigid_rotor, uniform_beam
from rotor_opt.elements.shaft import section_properties, shear_coefficient

E, NU, RHO = 2.1e11, 0.3, 7850.0
G_MOD = E / (2 * (1 + NU))


def exact_timoshenko_simply_supported(n, length, diameter):
    """Lower root of the Timoshenko frequency equation of a simply supported beam, mode n:
    rho^2 I/(k G) w^4 - (rho A + rho I a^2 (1 + E/(k G))) w^2 + E I a^4 = 0, a = n pi / L
    (Timoshenko 1921; e.g. Han, Benaroya & Wei, J. Sound Vib. 225 (1999), eq. for the
    simply supported Timoshenko beam)."""
    area, inertia = section_properties(diameter, 0.0)
    kappa = shear_coefficient(NU, 0.0, diameter)
    a = n * math.pi / length
    c4 = RHO ** 2 * inertia / (kappa * G_MOD)
    c2 = RHO * area + RHO * inertia * a ** 2 * (1 + E / (kappa * G_MOD))
    c0 = E * inertia * a ** 4
    return math.sqrt((c2 - math.sqrt(c2 ** 2 - 4 * c4 * c0)) / (2 * c4))


def simply_supported_frequencies(elements, length=1.0, diameter=0.1, count=4, **kw):
    # A pinned end is a stiff translational support without tilt stiffness: 1e6 times the
    # beam's midspan stiffness keeps the penalty error near 1e-6.
    area, inertia = section_properties(diameter, 0.0)
    penalty = 1e6 * 48 * E * inertia / length ** 3
    model = ro.build_model(ro.problem_from_dict(
        uniform_beam(length, diameter, elements, penalty, **kw)))
    forward = ro.modal_analysis(model, 0.0).forward()
    return np.array([m.frequency_rad_s for m in forward[:count]])


def test_timoshenko_simply_supported_first_four_within_0p1_percent():
    exact = np.array([exact_timoshenko_simply_supported(n, 1.0, 0.1) for n in range(1, 5)])
    model = simply_supported_frequencies(40)
    error = np.abs(model / exact - 1)
    assert error.max() < 1e-3, error
    # The reference must discriminate: Euler-Bernoulli differs by more than the tolerance.
    euler = simply_supported_frequencies(40, beam_model="euler-bernoulli", rotary_inertia=False)
    assert np.abs(euler / exact - 1)[1:].min() > 1e-2


def exact_rayleigh_simply_supported(n, length, diameter):
    """Rayleigh beam (bending with rotary inertia, no shear):
    w^2 = E I a^4 / (rho A + rho I a^2)."""
    area, inertia = section_properties(diameter, 0.0)
    a = n * math.pi / length
    return math.sqrt(E * inertia * a ** 4 / (RHO * area + RHO * inertia * a ** 2))


def _rates(errors):
    return [math.log2(errors[k] / errors[k + 1]) for k in range(len(errors) - 1)]


def test_mesh_convergence_rate_bending_is_fourth_order():
    """Cubic Hermite bending with consistent mass: frequency error O(h^4)."""
    exact = exact_rayleigh_simply_supported(2, 1.0, 0.1)
    errors = [abs(simply_supported_frequencies(n, count=2, beam_model="euler-bernoulli")[1]
                  / exact - 1) for n in (4, 8, 16)]
    assert all(3.8 < r < 4.2 for r in _rates(errors)), (errors, _rates(errors))


def test_mesh_convergence_rate_timoshenko_is_second_order():
    """The shear part converges as O(h^2): the element's shape functions are the static
    solutions under nodal loads, so its shear strain is constant per element, while a mode's
    shear strain varies along it (docs/theory.md, 'Convergence of the Timoshenko element')."""
    exact = exact_timoshenko_simply_supported(2, 1.0, 0.1)
    errors = [abs(simply_supported_frequencies(n, count=2)[1] / exact - 1)
              for n in (8, 16, 32)]
    rates = _rates(errors)
    assert 1.9 < rates[-1] < 2.2 and rates[0] > rates[-1], (errors, rates)
    assert errors[-1] < errors[0] / 15


# Shaft stiffening of the rigid rotor: its flexibility lowers the frequencies by 7.7e-7
# relative at 8000 rad/s (1.5e-2 / stiffening at 0 and 2000 rad/s, 7.7e-2 / stiffening at
# 8000: measured for 1e2 to 1e5). The catalog's default 1e6 makes max|K| ~ 1e9 times the support
# stiffness: the dense eigen solve's round-off then scatters the frequencies by up to 1.7e-6
# (measured: 2e-7 to 1.7e-6 when E changes by 1e-9 relative), 6 times below the tolerance; with
# 1e5 it is 1-3e-7.
RIGID_STIFFENING = 1e5


@pytest.mark.parametrize("speed", [0.0, 2000.0, 8000.0])
def test_rigid_rotor_cylindrical_and_conical_whirl(speed):
    length, diameter, k = 0.2, 0.03, 1e6
    disc = {"mass": 1.5, "polar_inertia": 4e-3, "diametral_inertia": 2.2e-3}
    model = ro.build_model(ro.problem_from_dict(rigid_rotor(length, diameter, k, disc=disc,
                                                            stiffening=RIGID_STIFFENING)))
    area, inertia = section_properties(diameter, 0.0)
    shaft_mass = RHO * area * length
    mass = shaft_mass + disc["mass"]
    # Shaft inertias about its centre: translational plus the sections' rotary inertia.
    diametral = shaft_mass * length ** 2 / 12 + RHO * inertia * length + disc["diametral_inertia"]
    polar = 2 * RHO * inertia * length + disc["polar_inertia"]
    tilt = 2 * k * (length / 2) ** 2
    cylindrical = math.sqrt(2 * k / mass)
    root = math.sqrt((polar * speed) ** 2 + 4 * diametral * tilt)
    conical_forward = (polar * speed + root) / (2 * diametral)
    conical_backward = (-polar * speed + root) / (2 * diametral)
    result = ro.modal_analysis(model, speed)
    forward = sorted(m.frequency_rad_s for m in result.forward())[:2]
    backward = sorted(m.frequency_rad_s for m in result.backward())[:2]
    expected_forward = sorted([cylindrical, conical_forward])
    expected_backward = sorted([cylindrical, conical_backward])
    assert np.allclose(forward, expected_forward, rtol=1e-5)
    assert np.allclose(backward, expected_backward, rtol=1e-5)


def test_jeffcott_unbalance_amplitude_and_phase():
    length, diameter, m, kb, c, me = 0.5, 0.012, 2.0, 5e5, 20.0, 1e-5
    model = ro.build_model(ro.problem_from_dict(
        jeffcott_rotor(length, diameter, m, kb, c, me)))
    area, inertia = section_properties(diameter, 0.0)
    kappa = shear_coefficient(NU, 0.0, diameter)
    # Midspan compliance of a pinned-pinned Timoshenko beam plus the two supports in series.
    compliance = (length ** 3 / (48 * E * inertia) + length / (4 * kappa * G_MOD * area)
                  + 1 / (2 * kb))
    k = 1 / compliance
    critical = math.sqrt(k / m)
    speeds = critical * np.array([0.3, 0.9, 1.0, 1.1, 3.0])
    result = ro.unbalance_response(model, speeds)
    expected = me * speeds ** 2 / (k - m * speeds ** 2 + 1j * c * speeds)
    # The elements are exact for the static deflection and the shaft's mass (density 1e-6) is
    # 3e-11 of the disc's: measured 7.7e-11 relative in amplitude and 2.8e-10 rad in phase
    # (at the critical speed, where a relative error e of k or m moves the phase by
    # e / (2 zeta)), so 1e-9 and 1e-8 rad (were 1e-6 and 1e-6 rad + 1e-5 relative).
    assert np.allclose(result.amplitude[:, 0], np.abs(expected), rtol=1e-9, atol=0)
    assert np.allclose(result.phase[:, 0], np.angle(expected), rtol=0, atol=1e-8)
