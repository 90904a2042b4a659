"""Rotors saved by ROSS (ross-rotordynamics 2.3.0) and ROSS's modes of them, for
`rotor-opt import-ross` and `rotor_opt.to_ross` (tests/test_ross_interchange.py).

    python benchmarks/ross_interchange_references.py
        # needs ROSS (pip install -e '.[bench]'); writes tests/data/ross/<name>.toml
        # (ROSS's Rotor.save) and tests/data/ross_interchange.json (ROSS's modes)

Every file is written by ROSS's own `Rotor.save`; ROSS's modes are those of the rotor ROSS
reads back from that file (`Rotor.load`), i.e. of what the file means to ROSS. The rotors:

  rotor_example        ross.rotor_example(): ROSS's doctest rotor (6 elements, 2 discs,
                       anisotropic undamped bearings)
  rotor_example_6dof   ross.rotor_example_6dof(): Euler-Bernoulli without rotary inertia,
                       bearings with an axial stiffness kzz (listed by the import)
  rotor6_overhung      ross/tests/test_rotor_assembly.py rotor6: overhung, isotropic
  rotor8_tables        ross/tests/test_rotor_assembly.py rotor8: 2-point speed tables (50 and
                       5000 rad/s), damped; compared inside the table only
  rotor2_bearing_mass  ross/tests/test_rotor_assembly.py rotor2_bearing_mass: bearing mass mxx
  global_index         ross/tests/test_rotor_assembly.py test_global_index: both bearings in
                       housings (n_link, PointMass, a support at the link node)
  features             built here: two materials, a hollow section, tags that name sections,
                       discs by inertia and from geometry, a cross-coupled bearing with a
                       4-point table and added mass, a 5-point table sampled from a cubic (ROSS's
                       smoothing spline reproduces it), a SealElement, a bearing in a housing
                       with an anisotropic damped mount, rated_w. Everything is carried
                       exactly.
  not_carried          built here: what rotor_opt cannot carry (a tapered element, Hutchinson's
                       shear coefficient, one element not gyroscopic, proportional damping,
                       an element side by side with another, axial kzz and cross-coupled
                       bearing mass, a housing of anisotropic mass, a BallBearingElement). Its
                       ROSS reference is its twin `not_carried_as_listed`: the same rotor with
                       exactly what the import's list says (tapered -> mean diameters,
                       Cowper, gyroscopic, no alpha/beta, no side element, no kzz/mxy, no
                       housing chain): so the list is checked to be true.
  roundtrip_disc_rotor, roundtrip_micro_turbine
                       rotor_opt.to_ross of problems/disc_rotor.toml and of
                       problems/micro_turbine.toml without its gap, saved by ROSS: the round
                       trip problem -> ROSS file -> import -> the same problem

Modes stored per speed: the N_LATERAL lowest lateral modes of ROSS (mode_type 'Lateral'; its
axial and torsional modes have no counterpart in rotor_opt), from run_modal(speed,
num_modes=NUM_MODES, sparse=False) (a full scipy.linalg.eig of the state matrix): wd, log
dec, eigenvalue, ROSS's whirl label and the forward fraction of the eigenvector (the share of
forward-whirling circles, sum |r+|^2 / sum (|r+|^2 + |r-|^2) over the shaft nodes).
"""
from __future__ import annotations

import json
import math
import platform
import sys
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data"
N_LATERAL = 8
NUM_MODES = 64  # run_modal returns num_modes // 2 frequencies: room for axial/torsional ones


def rotor_example(rs):
    return rs.rotor_example()


def rotor_example_6dof(rs):
    return rs.rotor_example_6dof()


def _uniform_shaft(rs, n, length=0.25, i_d=0.0, o_d=0.05):
    return [rs.ShaftElement(length, i_d, o_d, material=rs.materials.steel, shear_effects=True,
                            rotary_inertia=True, gyroscopic=True) for _ in range(n)]


def rotor6_overhung(rs):
    """ross/tests/test_rotor_assembly.py, fixture rotor6."""
    disk0 = rs.DiskElement.from_geometry(5, rs.materials.steel, 0.07, 0.05, 0.28)
    disk1 = rs.DiskElement.from_geometry(10, rs.materials.steel, 0.07, 0.05, 0.35)
    bearing0 = rs.BearingElement(2, kxx=1e6, kyy=1e6, cxx=0)
    bearing1 = rs.BearingElement(8, kxx=1e6, kyy=1e6, cxx=0)
    return rs.Rotor(_uniform_shaft(rs, 10), [disk0, disk1], [bearing0, bearing1])


def rotor8_tables(rs):
    """ross/tests/test_rotor_assembly.py, fixture rotor8."""
    disk0 = rs.DiskElement.from_geometry(2, rs.materials.steel, 0.07, 0.05, 0.28)
    disk1 = rs.DiskElement.from_geometry(4, rs.materials.steel, 0.07, 0.05, 0.35)
    stf, c, frequency = [1e7, 1.5e7], [1e3, 1.5e3], [50, 5000]
    bearing0 = rs.BearingElement(0, kxx=stf, kyy=stf, cxx=c, cyy=c, frequency=frequency)
    bearing1 = rs.BearingElement(6, kxx=stf, kyy=stf, cxx=c, cyy=c, frequency=frequency)
    return rs.Rotor(_uniform_shaft(rs, 6), [disk0, disk1], [bearing0, bearing1])


def rotor2_bearing_mass(rs):
    """ross/tests/test_rotor_assembly.py, fixture rotor2_bearing_mass."""
    disk0 = rs.DiskElement.from_geometry(1, rs.materials.steel, 0.07, 0.05, 0.28)
    bearing0 = rs.BearingElement(0, kxx=1e6, cxx=0, mxx=20e-3)
    bearing1 = rs.BearingElement(2, kxx=1e6, cxx=0, mxx=20e-3)
    return rs.Rotor(_uniform_shaft(rs, 2), [disk0], [bearing0, bearing1])


def global_index(rs):
    """ross/tests/test_rotor_assembly.py, test_global_index."""
    steel = rs.materials.steel
    disk0 = rs.DiskElement.from_geometry(n=2, material=steel, width=0.07, i_d=0.05, o_d=0.28)
    disk1 = rs.DiskElement.from_geometry(n=4, material=steel, width=0.07, i_d=0.05, o_d=0.28)
    bearing0 = rs.BearingElement(0, n_link=7, kxx=1e6, kyy=0.8e6, cxx=0)
    support0 = rs.BearingElement(7, kxx=1e6, kyy=0.8e6, cxx=0, tag="Support0")
    bearing1 = rs.BearingElement(6, n_link=8, kxx=1e6, kyy=0.8e6, cxx=0)
    support1 = rs.BearingElement(8, kxx=1e6, kyy=0.8e6, cxx=0, tag="Support1")
    return rs.Rotor(_uniform_shaft(rs, 6), [disk0, disk1],
                    [bearing0, bearing1, support0, support1],
                    [rs.PointMass(7, m=1.0), rs.PointMass(8, m=1.0)])


def _cubic(p, speeds):
    return [sum(c * s ** k for k, c in enumerate(p)) for s in speeds]


def features(rs):
    steel = rs.Material(name="steel_f", rho=7850.0, E=2.05e11, G_s=7.9e10)
    alu = rs.Material(name="alu", rho=2700.0, E=7.0e10, G_s=2.6e10)
    shaft = [rs.ShaftElement(0.05, 0.0, 0.03, material=steel, tag=f"shaft {k}")
             for k in range(3)]
    shaft += [rs.ShaftElement(0.05, 0.02, 0.04, material=alu, tag=f"sleeve {k}")
              for k in range(4)]
    shaft += [rs.ShaftElement(0.05, 0.0, 0.03, material=steel, tag=f"shaft {k}")
              for k in range(3, 6)]
    discs = [rs.DiskElement(n=5, m=2.0, Id=0.01, Ip=0.018, tag="impeller"),
             rs.DiskElement.from_geometry(n=9, material=steel, width=0.02, i_d=0.03, o_d=0.09,
                                          tag="thrust collar")]
    f4 = [0.0, 500.0, 1000.0, 1500.0]
    journal = rs.BearingElement(
        n=1, frequency=f4, tag="journal a",
        kxx=[2e6, 2.2e6, 2.6e6, 3.1e6], kyy=[1.5e6, 1.7e6, 2.0e6, 2.2e6],
        kxy=[0.0, 1e5, 2.5e5, 4e5], kyx=[0.0, -0.8e5, -2e5, -3.5e5],
        cxx=[400.0, 380.0, 350.0, 330.0], cyy=[350.0, 340.0, 320.0, 300.0],
        cxy=[0.0, 5.0, 8.0, 10.0], cyx=[0.0, -4.0, -7.0, -9.0],
        mxx=[0.01] * 4, myy=[0.01] * 4)
    f5 = [0.0, 400.0, 800.0, 1200.0, 1600.0]
    foil = rs.BearingElement(
        n=7, frequency=f5, tag="foil",
        kxx=_cubic([1e6, 200.0, 0.1, 1e-5], f5), kyy=_cubic([8e5, 150.0, 0.12, -2e-5], f5),
        kxy=_cubic([0.0, 50.0, 0.01], f5), kyx=_cubic([0.0, -40.0, -0.01], f5),
        cxx=_cubic([200.0, -0.02, 1e-5], f5), cyy=_cubic([180.0, -0.01, 5e-6], f5))
    ball = rs.BearingElement(n=9, n_link=11, kxx=5e7, kyy=5e7, cxx=50.0, cyy=50.0,
                             tag="journal b")
    mount = rs.BearingElement(n=11, kxx=2e6, kyy=3e6, kxy=1e5, kyx=-1e5, cxx=300.0, cyy=400.0,
                              tag="o-ring")
    seal = rs.SealElement(n=3, kxx=2e4, kyy=2e4, kxy=5e3, kyx=-5e3, cxx=20.0, cyy=20.0,
                          tag="seal")
    # (ROSS 2.3 gives every PointMass 3 DOFs of its own, so one at a shaft node leaves M
    # singular: point masses sit at link nodes)
    masses = [rs.PointMass(n=11, m=0.5, tag="sleeve")]
    return rs.Rotor(shaft, discs, [journal, foil, ball, mount, seal], masses, rated_w=1200.0)


def _not_carried(rs, as_listed):
    """The rotor with what rotor_opt cannot carry, or (as_listed) with exactly what the
    import says it carries instead."""
    steel = rs.Material(name="steel_n", rho=7850.0, E=2.05e11, G_s=7.9e10)
    soft = rs.Material(name="soft", rho=7850.0, E=1e4, G_s=1e4 / 2.6)
    options = [dict(), dict(shear_method_calc="hutchinson"), dict(odr=0.05), dict(),
               dict(alpha=2.0, beta=1e-5), dict(alpha=2.0, beta=1e-5)]
    shaft = []
    for k, extra in enumerate(options):
        extra = dict(extra)
        if as_listed:
            extra.pop("shear_method_calc", None)
            extra.pop("alpha", None)
            extra.pop("beta", None)
            if "odr" in extra:
                extra = dict(odr=0.045)
        odl = 0.045 if as_listed and "odr" in extra else 0.04
        shaft.append(rs.ShaftElement(0.1, 0.0, odl, material=steel, n=k, tag=f"shaft {k}",
                                     gyroscopic=as_listed or k != 0, **extra))
    if not as_listed:
        shaft.append(rs.ShaftElement(0.1, 0.04, 0.06, material=soft, n=3, tag="sleeve"))
    discs = [rs.DiskElement(n=3, m=4.0, Id=0.02, Ip=0.035, tag="wheel")]
    ball = rs.BallBearingElement(n=0, n_balls=8, d_balls=0.01, fs=500.0, alpha=math.pi / 6,
                                 tag="ball")
    axial = {} if as_listed else dict(kzz=1e6, mxy=0.05, myx=0.05)
    journal = rs.BearingElement(n=6, kxx=1e7, kyy=1.2e7, cxx=100.0, cyy=100.0, tag="journal",
                                **axial)
    bearings, masses = [ball, journal], []
    if not as_listed:
        bearings += [rs.BearingElement(n=4, n_link=7, kxx=1e6, cxx=0.0, tag="to housing"),
                     rs.BearingElement(n=7, kxx=1e5, cxx=10.0, tag="housing mount")]
        masses = [rs.PointMass(n=7, mx=1.0, my=2.0, mz=1.0, tag="housing")]
    return rs.Rotor(shaft, discs, bearings, masses)


def not_carried(rs):
    return _not_carried(rs, as_listed=False)


def not_carried_as_listed(rs):
    return _not_carried(rs, as_listed=True)


def _problem(name, dry=False):
    sys.path.insert(0, str(ROOT))
    import rotor_opt as ro

    problem = ro.load_problem(ROOT / "problems" / f"{name}.toml")
    return problem.replace(confinements=()) if dry else problem


def roundtrip_disc_rotor(rs):
    import rotor_opt as ro

    return ro.to_ross(_problem("disc_rotor"))


def roundtrip_micro_turbine(rs):
    import rotor_opt as ro

    return ro.to_ross(_problem("micro_turbine", dry=True))


# name -> (builder, speeds rad/s, where the rotor comes from)
ROTORS = {
    "rotor_example": (rotor_example, [0.0, 250.0, 1000.0], "ross.rotor_example()"),
    "rotor_example_6dof": (rotor_example_6dof, [0.0, 250.0], "ross.rotor_example_6dof()"),
    "rotor6_overhung": (rotor6_overhung, [0.0, 500.0],
                        "ross/tests/test_rotor_assembly.py: rotor6"),
    "rotor8_tables": (rotor8_tables, [100.0, 1000.0, 4000.0],
                      "ross/tests/test_rotor_assembly.py: rotor8"),
    "rotor2_bearing_mass": (rotor2_bearing_mass, [0.0, 500.0],
                            "ross/tests/test_rotor_assembly.py: rotor2_bearing_mass"),
    "global_index": (global_index, [0.0, 500.0],
                     "ross/tests/test_rotor_assembly.py: test_global_index"),
    "features": (features, [0.0, 600.0, 1400.0], "benchmarks/ross_interchange_references.py"),
    "not_carried": (not_carried, [0.0, 500.0], "benchmarks/ross_interchange_references.py"),
    "roundtrip_disc_rotor": (roundtrip_disc_rotor, [0.0, 1047.1975511965977],
                             "rotor_opt.to_ross(problems/disc_rotor.toml)"),
    "roundtrip_micro_turbine": (roundtrip_micro_turbine, [0.0, 15707.963267948966],
                                "rotor_opt.to_ross(problems/micro_turbine.toml without its "
                                "gap)"),
}
REFERENCE_TWINS = {"not_carried": not_carried_as_listed}


def _forward_fraction(rotor, vector):
    forward = backward = 0.0
    nd = rotor.number_dof
    for node in rotor.nodes:
        x, y = vector[nd * node], vector[nd * node + 1]
        forward += abs(x + 1j * y) ** 2 / 4
        backward += abs(x - 1j * y) ** 2 / 4
    return forward / (forward + backward)


def lateral_modes(rotor, speed):
    """ROSS's N_LATERAL lowest lateral modes at `speed` (module docstring)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        modal = rotor.run_modal(speed, num_modes=NUM_MODES, sparse=False)
        whirl = modal.whirl_direction()
    lateral = [k for k in range(len(modal.wd)) if modal.shapes[k].mode_type == "Lateral"]
    lateral = lateral[:N_LATERAL]
    assert len(lateral) == N_LATERAL, "fewer lateral modes than N_LATERAL"
    return {"speed": float(speed),
            "wd": [float(modal.wd[k]) for k in lateral],
            "log_dec": [float(modal.log_dec[k]) for k in lateral],
            "eigenvalue": [[float(modal.evalues[k].real), float(modal.evalues[k].imag)]
                           for k in lateral],
            "whirl_ross": [str(whirl[k]) for k in lateral],
            "forward_fraction": [_forward_fraction(rotor, modal.evectors[:rotor.ndof, k])
                                 for k in lateral]}


def main():
    sys.path.insert(0, str(ROOT))
    import rotor_opt as ro

    rs = ro.io.ross.ross_package()
    import scipy

    (DATA / "ross").mkdir(parents=True, exist_ok=True)
    out = {"generator": "benchmarks/ross_interchange_references.py",
           "versions": {"ross": rs.__version__, "numpy": np.__version__,
                        "scipy": scipy.__version__, "python": platform.python_version()},
           "modes": f"the {N_LATERAL} lowest lateral modes (mode_type 'Lateral') of "
                    f"run_modal(speed, num_modes={NUM_MODES}, sparse=False) on Rotor.load of "
                    "the saved file", "rotors": {}}
    for name, (build, speeds, origin) in ROTORS.items():
        path = DATA / "ross" / f"{name}.toml"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            build(rs).save(path)
            loaded = rs.Rotor.load(path)
            reference = REFERENCE_TWINS[name](rs) if name in REFERENCE_TWINS else loaded
        entry = {"file": f"ross/{name}.toml", "origin": origin,
                 "reference": REFERENCE_TWINS[name].__name__ if name in REFERENCE_TWINS
                 else "the saved rotor",
                 "ross_nodes_pos": [float(z) for z in reference.nodes_pos],
                 "ross_discs": [{"tag": d.tag, "n": int(d.n), "m": float(d.m),
                                 "Id": float(d.Id), "Ip": float(d.Ip)}
                                for d in reference.disk_elements],
                 "modal": [lateral_modes(reference, s) for s in speeds]}
        out["rotors"][name] = entry
        print(f"{name}: {path.stat().st_size} bytes, wd at {speeds[-1]:g} rad/s "
              f"{np.round(entry['modal'][-1]['wd'], 2).tolist()}", flush=True)
    (DATA / "ross_interchange.json").write_text(json.dumps(out, indent=1) + "\n")
    print("wrote", DATA / "ross_interchange.json")


if __name__ == "__main__":
    main()
