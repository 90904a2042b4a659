"""Peer-reference data from ROSS (ross-rotordynamics 2.3.0) for rotor_opt's general linear supports.

    python benchmarks/ross_general_references.py [--full FULL.json]
        # needs ROSS (pip install -e '.[bench]'); writes tests/data/ross_general.json, the
        # numbers tests/test_general_supports.py compares with (and, with --full, everything)

Every rotor is described by a plain dict (ROTORS below, stored verbatim in the JSON under
"rotors"); build_ross() turns such a dict into a ross.Rotor with the same mapping as
benchmarks/bench_ross.py (ShaftElement with shear_effects / rotary_inertia /
gyroscopic, Cowper shear coefficient (ROSS default), DiskElement.from_geometry, BearingElement).

Rotors (all: one steel shaft 0.5 m, 25 mm, 20 equal Timoshenko elements, nodes 0..20 at
z = 0.025 * i; disc 120/25 mm x 20 mm at node 7; bearings at nodes 1 and 19):
  a_anisotropic         kxx != kyy, no cross terms, light damping
  b0_cross_constant     isotropic k, c, constant kxy = -kyx = q (sign-convention demonstrator)
  b_cross_speed         kxy = -kyx = a * speed (2-point linear table) -> onset of instability
  c_speed_tables        5-point speed tables (anisotropic, cross-coupled K and C)
  d_housing             ball bearing (n -> n_link) + PointMass housing + anisotropic O-ring
                        to ground
  iso_limit             a_anisotropic with kxx = kyy (isotropic limit, for rotor_opt's
                        isotropic model)
  disc_rotor_bench      problems/disc_rotor.toml as mapped by bench_ross.py (check only)

All numbers SI: m, kg, s, N, Pa, rad, rad/s. JSON floats are written by Python's json (repr of
the double: round-trips exactly). Complex numbers are [re, im].
"""
from __future__ import annotations

import copy
import json
import math
import os
import platform
import sys
import warnings

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, os.pardir, "tests", "data", "ross_general.json")

N_STORE = 16          # ROSS modes stored per speed (ROSS's wd order, all mode types)
N_LATERAL = 8         # lowest lateral modes used for comparisons / least log dec
NUM_MODES = 2 * N_STORE  # run_modal(num_modes=...): ROSS returns num_modes // 2 frequencies
SPARSE = False        # full scipy.linalg.eig of the state matrix (no ARPACK truncation)


def _import_ross():
    """ROSS imported with fds 1/2 silenced (CoolProp prints a REFPROP banner from C)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        os.dup2(null.fileno(), 2)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                import ross
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
    return ross


# ----------------------------------------------------------------------------------------------
# Rotor descriptions (plain dicts; everything another tool needs to rebuild the same rotor)
# ----------------------------------------------------------------------------------------------

E_STEEL = 205e9
NU_STEEL = 0.29
STEEL = {"density": 7850.0, "youngs_modulus": E_STEEL, "poisson_ratio": NU_STEEL,
         "shear_modulus": E_STEEL / (2.0 * (1.0 + NU_STEEL))}

ELEMENT_OPTIONS = {"shear_effects": True, "rotary_inertia": True, "gyroscopic": True,
                   "shear_method_calc": "cowper"}

UNITS = {"length": "m", "mass": "kg", "stiffness": "N/m", "damping": "N*s/m",
         "speed": "rad/s", "frequency": "rad/s", "angle": "rad", "unbalance": "kg*m",
         "inertia": "kg*m^2", "modulus": "Pa", "density": "kg/m^3"}


def _base(name, description):
    n_el, length = 20, 0.5
    return {
        "name": name,
        "description": description,
        "units": UNITS,
        "materials": {"steel": dict(STEEL)},
        "shaft_sections": [{"length": length, "elements": n_el, "outer_diameter": 0.025,
                            "inner_diameter": 0.0, "material": "steel"}],
        "element_length": length / n_el,
        "node_positions": [i * length / n_el for i in range(n_el + 1)],
        "element_options": dict(ELEMENT_OPTIONS),
        "discs": [{"name": "disc", "node": 7, "position": 7 * length / n_el,
                   "outer_diameter": 0.12, "inner_diameter": 0.025, "thickness": 0.02,
                   "material": "steel", "from_geometry": True}],
        "bearings": [],
        "point_masses": [],
        "analysis": {},
    }


def _brg(name, node, kxx, kyy, cxx, cyy, kxy=0.0, kyx=0.0, cxy=0.0, cyx=0.0, n_link=None,
         frequency=None):
    return {"name": name, "node": node, "n_link": n_link, "frequency": frequency,
            "coefficients": {"kxx": kxx, "kyy": kyy, "kxy": kxy, "kyx": kyx,
                             "cxx": cxx, "cyy": cyy, "cxy": cxy, "cyx": cyx}}


UNBALANCE = {"node": 7, "magnitude": 1e-5, "phase": math.radians(30.0), "phase_deg": 30.0}


def rotor_a():
    r = _base("a_anisotropic", "anisotropic direct stiffness, no cross terms, light damping")
    r["bearings"] = [_brg("bearing_a", 1, 2e5, 5e5, 20.0, 20.0),
                     _brg("bearing_b", 19, 2e5, 5e5, 20.0, 20.0)]
    r["analysis"] = {"modal_speeds": [0.0, 500.0, 1000.0, 2000.0, 4000.0],
                     "unbalance": dict(UNBALANCE), "response_nodes": [7, 1],
                     "response_speeds": [150.0, 280.0, 330.0, 420.0, 480.0, 600.0, 800.0,
                                         1200.0, 2000.0, 3000.0]}
    return r


def rotor_iso():
    r = rotor_a()
    r["name"] = "iso_limit"
    r["description"] = "a_anisotropic with kxx = kyy = 2e5 (isotropic limit)"
    r["bearings"] = [_brg("bearing_a", 1, 2e5, 2e5, 20.0, 20.0),
                     _brg("bearing_b", 19, 2e5, 2e5, 20.0, 20.0)]
    return r


def rotor_b0():
    q = 3e4
    r = _base("b0_cross_constant", "isotropic k = 3e5, c = 100, constant kxy = -kyx = 3e4 "
              "(destabilises forward whirl: forward log decs drop, backward rise)")
    r["bearings"] = [_brg("bearing_a", 1, 3e5, 3e5, 100.0, 100.0, kxy=q, kyx=-q),
                     _brg("bearing_b", 19, 3e5, 3e5, 100.0, 100.0, kxy=q, kyx=-q)]
    r["analysis"] = {"modal_speeds": [0.0, 1000.0, 2000.0],
                     "unbalance": dict(UNBALANCE), "response_nodes": [7, 1],
                     "response_speeds": [150.0, 300.0, 360.0, 380.0, 420.0, 600.0, 800.0,
                                         1200.0, 2000.0, 3000.0]}
    return r


CROSS_RATE = 20.0  # N*s/m: kxy = CROSS_RATE * speed, kyx = -kxy


def rotor_b():
    smax = 4000.0
    r = _base("b_cross_speed", "isotropic k = 3e5, c = 100; kxy = -kyx = 20 N*s/m * speed "
              "(2-point table at 0 and 4000 rad/s, ROSS interpolates linearly and "
              "extrapolates); onset of forward instability near 1.9e3 rad/s")
    freq = [0.0, smax]

    def tab(v):
        return [v, v]
    r["bearings"] = [
        _brg(name, node, tab(3e5), tab(3e5), tab(100.0), tab(100.0),
             kxy=[0.0, CROSS_RATE * smax], kyx=[0.0, -CROSS_RATE * smax],
             cxy=tab(0.0), cyx=tab(0.0), frequency=freq)
        for name, node in (("bearing_a", 1), ("bearing_b", 19))]
    for b in r["bearings"]:
        b["table_polynomials"] = {"kxx": [3e5], "kyy": [3e5], "cxx": [100.0], "cyy": [100.0],
                                  "kxy": [0.0, CROSS_RATE], "kyx": [0.0, -CROSS_RATE],
                                  "cxy": [0.0], "cyx": [0.0]}
    r["analysis"] = {"modal_speeds": [0.0, 1000.0, 2000.0, 3000.0],
                     "onset": {"bracket": [1000.0, 3000.0], "rtol": 1e-6,
                               "criterion": f"least log dec of the {N_LATERAL} lowest "
                                            "lateral modes = 0"},
                     "unbalance": dict(UNBALANCE), "response_nodes": [7, 1],
                     "response_speeds": [150.0, 300.0, 360.0, 380.0, 420.0, 600.0, 800.0,
                                         1200.0, 1500.0, 1800.0]}
    return r


# speed tables of c_speed_tables: coefficient = sum_i p[i] * speed**i (sampled at the nodes)
C_FREQ = [0.0, 1000.0, 2000.0, 3000.0, 4000.0]
C_POLY_A = {"kxx": [2.0e5, 40.0, 0.01], "kyy": [1.5e5, 30.0, 0.008],
            "kxy": [0.0, 12.0, 0.002], "kyx": [0.0, -10.0, -0.0015],
            "cxx": [300.0, -0.05, 5e-6], "cyy": [250.0, -0.04, 4e-6],
            "cxy": [2.0, 0.01], "cyx": [-1.0, -0.008]}


def _poly(p, s):
    return sum(c * s ** i for i, c in enumerate(p))


def rotor_c():
    r = _base("c_speed_tables", "foil/aero-like speed tables (5 speeds, anisotropic, cross-"
              "coupled stiffness and damping); bearing_b = 1.2 x bearing_a")
    bearings = []
    for name, node, scale in (("bearing_a", 1, 1.0), ("bearing_b", 19, 1.2)):
        polys = {k: [scale * c for c in p] for k, p in C_POLY_A.items()}
        tables = {k: [_poly(p, s) for s in C_FREQ] for k, p in polys.items()}
        b = _brg(name, node, tables["kxx"], tables["kyy"], tables["cxx"], tables["cyy"],
                 kxy=tables["kxy"], kyx=tables["kyx"], cxy=tables["cxy"], cyx=tables["cyx"],
                 frequency=list(C_FREQ))
        b["table_polynomials"] = polys
        bearings.append(b)
    r["bearings"] = bearings
    r["analysis"] = {"modal_speeds": [0.0, 1000.0, 2000.0, 2500.0, 3000.0, 4000.0],
                     "unbalance": dict(UNBALANCE), "response_nodes": [7, 1],
                     "response_speeds": [200.0, 350.0, 450.0, 550.0, 700.0, 1000.0, 1500.0,
                                         2000.0, 3000.0, 4000.0]}
    return r


def rotor_d():
    kb, mh = 5e6, 0.3
    r = _base("d_housing", "ball bearing kb = 5e6 (isotropic, undamped) from shaft node to a "
              "housing PointMass 0.3 kg, housing to ground by an anisotropic O-ring "
              "(kx 2e5, ky 3e5, cx 60, cy 80)")
    r["bearings"] = [
        _brg("ball_a", 1, kb, kb, 0.0, 0.0, n_link=21),
        _brg("oring_a", 21, 2e5, 3e5, 60.0, 80.0),
        _brg("ball_b", 19, kb, kb, 0.0, 0.0, n_link=22),
        _brg("oring_b", 22, 2e5, 3e5, 60.0, 80.0)]
    r["point_masses"] = [
        {"name": "housing_a", "node": 21, "mx": mh, "my": mh, "mz": mh, "shaft_node": 1},
        {"name": "housing_b", "node": 22, "mx": mh, "my": mh, "mz": mh, "shaft_node": 19}]
    r["link_node_rule"] = ("ROSS 2.3.0: point-mass / link nodes are numbered after the last "
                           "shaft node (21 shaft nodes 0..20 -> first link node 21, then 22); "
                           "their global DOFs are 3 per node (x, y, z) appended after the "
                           "6*21 shaft DOFs: node 21 -> 126..128, node 22 -> 129..131")
    r["analysis"] = {"modal_speeds": [0.0, 1000.0, 2000.0, 4000.0],
                     "unbalance": dict(UNBALANCE), "response_nodes": [7, 1, 21],
                     "response_speeds": [150.0, 250.0, 300.0, 350.0, 450.0, 550.0, 700.0,
                                         1000.0, 2000.0, 3000.0]}
    return r


def rotor_disc_bench():
    """problems/disc_rotor.toml as bench_ross.py maps it (isotropic-limit check)."""
    r = {
        "name": "disc_rotor_bench",
        "description": "problems/disc_rotor.toml mapped as in bench_ross.py",
        "units": UNITS,
        "materials": {"steel": dict(STEEL)},
        "shaft_sections": [{"length": 0.4, "elements": 20, "outer_diameter": 0.02,
                            "inner_diameter": 0.0, "material": "steel"}],
        "element_length": 0.02,
        "node_positions": [i * 0.02 for i in range(21)],
        "element_options": dict(ELEMENT_OPTIONS),
        "discs": [{"name": "disc", "node": 7, "position": 0.14, "outer_diameter": 0.12,
                   "inner_diameter": 0.02, "thickness": 0.015, "material": "steel",
                   "from_geometry": True}],
        "bearings": [_brg("bearing_a", 1, 2e7, 2e7, 200.0, 200.0),
                     _brg("bearing_b", 19, 2e7, 2e7, 200.0, 200.0)],
        "point_masses": [],
        "analysis": {"modal_speeds": [10000.0 * 2 * math.pi / 60]},
    }
    return r


ROTORS = [rotor_a(), rotor_b0(), rotor_b(), rotor_c(), rotor_d(), rotor_iso(),
          rotor_disc_bench()]

# ----------------------------------------------------------------------------------------------
# ROSS model
# ----------------------------------------------------------------------------------------------


def build_ross(desc, rs):
    mats = {name: rs.Material(name=f"ref_{name}", rho=m["density"], E=m["youngs_modulus"],
                              G_s=m["shear_modulus"])
            for name, m in desc["materials"].items()}
    opt = desc["element_options"]
    shaft = []
    for sec in desc["shaft_sections"]:
        for _ in range(sec["elements"]):
            shaft.append(rs.ShaftElement(
                L=sec["length"] / sec["elements"], idl=sec["inner_diameter"],
                odl=sec["outer_diameter"], material=mats[sec["material"]],
                shear_effects=opt["shear_effects"], rotary_inertia=opt["rotary_inertia"],
                gyroscopic=opt["gyroscopic"], shear_method_calc=opt["shear_method_calc"]))
    discs = []
    for d in desc["discs"]:
        if d.get("from_geometry", True):
            discs.append(rs.DiskElement.from_geometry(
                n=d["node"], material=mats[d["material"]], width=d["thickness"],
                i_d=d["inner_diameter"], o_d=d["outer_diameter"], tag=d["name"]))
        else:
            discs.append(rs.DiskElement(n=d["node"], m=d["mass"], Id=d["diametral_inertia"],
                                        Ip=d["polar_inertia"], tag=d["name"]))
    bearings = []
    for b in desc["bearings"]:
        c = b["coefficients"]
        kw = {k: (np.array(v, dtype=float) if isinstance(v, list) else float(v))
              for k, v in c.items()}
        freq = None if b["frequency"] is None else np.array(b["frequency"], dtype=float)
        bearings.append(rs.BearingElement(n=b["node"], n_link=b["n_link"], frequency=freq,
                                          tag=b["name"], **kw))
    pms = [rs.PointMass(n=p["node"], mx=p["mx"], my=p["my"], mz=p["mz"], tag=p["name"])
           for p in desc["point_masses"]]
    return rs.Rotor(shaft, discs, bearings, pms)


def _c(z):
    return [float(np.real(z)), float(np.imag(z))]


def _fb(ru, rv):
    """Forward / backward circle radii of the orbit Re([ru, rv] e^{+i w t})."""
    return abs(ru + 1j * rv) / 2.0, abs(ru - 1j * rv) / 2.0


def bearing_coefficients(rotor, speed):
    out = {}
    for b in rotor.bearing_elements:
        K = b.K(speed)
        C = b.C(speed)
        out[b.tag] = {"K": [[float(K[0, 0]), float(K[0, 1])], [float(K[1, 0]), float(K[1, 1])]],
                      "C": [[float(C[0, 0]), float(C[0, 1])], [float(C[1, 0]), float(C[1, 1])]]}
    return out


def modal_at(rotor, speed, sparse_check=True):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        modal = rotor.run_modal(speed, num_modes=NUM_MODES, sparse=SPARSE)
        whirl = modal.whirl_direction()
    n_all = 2 * rotor.ndof
    n_kept = len(modal.evalues)
    modes = []
    nodes = rotor.nodes
    nd = rotor.number_dof
    for k in range(len(modal.wd)):
        shape = modal.shapes[k]
        vec = modal.evectors[: rotor.ndof, k]
        fw = bw = 0.0
        for n in nodes:
            f, b = _fb(vec[nd * n], vec[nd * n + 1])
            fw += f * f
            bw += b * b
        entry = {
            "index": k,
            "wd": float(modal.wd[k]),
            "wn": float(modal.wn[k]),
            "damping_ratio": float(modal.damping_ratio[k]),
            "log_dec": float(modal.log_dec[k]),
            "eigenvalue": _c(modal.evalues[k]),
            "mode_type": shape.mode_type,
            "whirl_ross": str(whirl[k]),
            "forward_fraction": fw / (fw + bw) if fw + bw > 0 else None,
        }
        if shape.mode_type == "Lateral":
            entry["kappa_nodes_ross"] = [float(o.kappa) for o in shape.orbits]
        modes.append(entry)
    assert all(m["eigenvalue"][1] > 0 for m in modes), "stored a mode with wd <= 0"
    lateral = [m["index"] for m in modes if m["mode_type"] == "Lateral"][:N_LATERAL]
    assert len(lateral) == N_LATERAL, "fewer than N_LATERAL lateral modes stored"
    res = {
        "speed": float(speed),
        "bearing_coefficients_ross": bearing_coefficients(rotor, speed),
        "n_state": n_all,
        "n_eigenvalues_removed_by_abs_filter": n_all - n_kept,
        "modes": modes,
        "lowest_lateral_indices": lateral,
        "lowest_lateral_wd": [modes[i]["wd"] for i in lateral],
        "lowest_lateral_log_dec": [modes[i]["log_dec"] for i in lateral],
        "lowest_lateral_whirl_ross": [modes[i]["whirl_ross"] for i in lateral],
        "least_log_dec_lowest_lateral": min(modes[i]["log_dec"] for i in lateral),
    }
    if sparse_check:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            sp = rotor.run_modal(speed, num_modes=NUM_MODES, sparse=True)
        wd_full = np.array([m["wd"] for m in modes])
        wd_sp = np.asarray(sp.wd, dtype=float)
        ld_sp = np.asarray(sp.log_dec, dtype=float)
        diffs = []
        for i in lateral:
            j = int(np.argmin(np.abs(wd_sp - wd_full[i])))
            diffs.append((abs(wd_sp[j] / wd_full[i] - 1), abs(ld_sp[j] - modes[i]["log_dec"])))
        res["sparse_check"] = {
            "settings": f"run_modal(speed, num_modes={NUM_MODES}, sparse=True) -> ARPACK eigs "
                        f"k={min(2 * NUM_MODES, max(NUM_MODES, n_all - 2))}, sigma=1",
            "max_rel_diff_wd_lowest_lateral": max(d[0] for d in diffs),
            "max_abs_diff_log_dec_lowest_lateral": max(d[1] for d in diffs)}
    return res


def least_log_dec(rotor, speed):
    r = modal_at(rotor, speed, sparse_check=False)
    i = int(np.argmin(r["lowest_lateral_log_dec"]))
    k = r["lowest_lateral_indices"][i]
    return r["least_log_dec_lowest_lateral"], r["modes"][k]


def onset(rotor, bracket, rtol):
    lo, hi = bracket
    flo, _ = least_log_dec(rotor, lo)
    fhi, _ = least_log_dec(rotor, hi)
    assert flo > 0 > fhi, (flo, fhi)
    it = 0
    while (hi - lo) > rtol * 0.01 * hi:  # 100x tighter than asked
        mid = 0.5 * (lo + hi)
        f, _ = least_log_dec(rotor, mid)
        if f > 0:
            lo = mid
        else:
            hi = mid
        it += 1
    mid = 0.5 * (lo + hi)
    f, mode = least_log_dec(rotor, mid)
    return {"speed": mid, "bracket_final": [lo, hi], "iterations": it,
            "least_log_dec_at_speed": f, "mode_at_onset": mode}


def unbalance(rotor, rs, ub, nodes, speeds):
    speeds = np.array(speeds, dtype=float)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        resp = rotor.run_unbalance_response(node=ub["node"], unbalance_magnitude=ub["magnitude"],
                                            unbalance_phase=ub["phase"], frequency=speeds)
        probes = []
        for n in nodes:
            probes += [rs.Probe(n, 0.0, tag=f"x{n}"), rs.Probe(n, math.pi / 2, tag=f"y{n}"),
                       rs.Probe(n, "major", tag=f"major{n}"),
                       rs.Probe(n, "minor", tag=f"minor{n}")]
        mag = resp.data_magnitude(probe=probes)
        pha = resp.data_phase(probe=probes)
    out = {"speeds": speeds.tolist(), "nodes": {}}
    n_shaft = len(rotor.nodes)
    for n in nodes:
        i0 = rotor.number_dof * n if n < n_shaft else rotor.number_dof * n_shaft + 3 * (n - n_shaft)
        X = resp.forced_resp[i0]
        Y = resp.forced_resp[i0 + 1]
        fb = [_fb(x, y) for x, y in zip(X, Y)]
        out["nodes"][str(n)] = {
            "dof_index_x": int(i0),
            "x_complex": [_c(z) for z in X],
            "y_complex": [_c(z) for z in Y],
            "x_amplitude": mag[f"x{n}"].tolist(),
            "y_amplitude": mag[f"y{n}"].tolist(),
            "x_phase_ross": pha[f"x{n}"].tolist(),
            "y_phase_ross": pha[f"y{n}"].tolist(),
            "x_phase_arg": [float(np.angle(z)) for z in X],
            "y_phase_arg": [float(np.angle(z)) for z in Y],
            "major_semi_axis_ross": mag[f"major{n}"].tolist(),
            "minor_semi_axis_ross": mag[f"minor{n}"].tolist(),
            "major_axis_angle_ross": pha[f"major{n}"].tolist(),
            "forward_radius": [f for f, b in fb],
            "backward_radius": [b for f, b in fb],
            "major_from_fb": [f + b for f, b in fb],
            "minor_from_fb": [abs(f - b) for f, b in fb],
        }
    return out


def disc_data(rotor, desc):
    out = []
    for d, e in zip(desc["discs"], rotor.disk_elements):
        out.append({"name": d["name"], "node": e.n, "mass": float(e.m),
                    "polar_inertia": float(e.Ip), "diametral_inertia": float(e.Id)})
    return out


def table_check(rotor, desc, speeds):
    """ROSS's interpolant vs the stored table (at the nodes) and vs the polynomials."""
    out = {}
    for b, e in zip(desc["bearings"], rotor.bearing_elements_by_tag):
        if b["frequency"] is None:
            continue
        f = np.array(b["frequency"])
        res = {"interpolator": {}, "max_abs_residual_at_table_nodes": {},
               "max_rel_diff_to_polynomial_at_analysis_speeds": {}}
        for k, tab in b["coefficients"].items():
            interp = getattr(e, f"{k}_interpolated")
            res["interpolator"][k] = type(interp).__name__
            res["max_abs_residual_at_table_nodes"][k] = float(
                np.max(np.abs(interp(f) - np.array(tab))))
            if "table_polynomials" in b:
                p = b["table_polynomials"][k]
                vals = np.array([float(interp(s)) for s in speeds])
                ref = np.array([_poly(p, s) for s in speeds])
                scale = max(np.max(np.abs(ref)), 1e-300)
                res["max_rel_diff_to_polynomial_at_analysis_speeds"][k] = float(
                    np.max(np.abs(vals - ref)) / scale)
        out[b["name"]] = res
    return out


# ----------------------------------------------------------------------------------------------
# Consistency checks
# ----------------------------------------------------------------------------------------------


def _lat_wd(rotor, speed):
    return np.array(modal_at(rotor, speed, sparse_check=False)["lowest_lateral_wd"])


def check_union(rs):
    """a_anisotropic at speed 0: planes decouple -> its frequencies = x-plane of an isotropic
    rotor with k = kxx  U  y-plane of one with k = kyy (each isotropic rotor has double roots)."""
    desc = rotor_a()
    rot = build_ross(desc, rs)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        m = rot.run_modal(0.0, num_modes=NUM_MODES, sparse=False)
    wd = sorted(float(w) for w, s in zip(m.wd, m.shapes) if s.mode_type == "Lateral")[:8]
    iso = []
    for key in ("kxx", "kyy"):
        d = copy.deepcopy(desc)
        for b in d["bearings"]:
            k = b["coefficients"][key]
            b["coefficients"]["kxx"] = b["coefficients"]["kyy"] = k
        r = build_ross(d, rs)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            mm = r.run_modal(0.0, num_modes=NUM_MODES, sparse=False)
        w = sorted(float(x) for x, s in zip(mm.wd, mm.shapes) if s.mode_type == "Lateral")
        iso += w[0:8:2]  # one of each degenerate pair
    iso = sorted(iso)[:8]
    return {"what": "speed 0: anisotropic wd == sorted(iso(kxx) U iso(kyy)) (one per pair)",
            "aniso_wd": wd, "union_wd": iso,
            "max_rel_diff": max(abs(a / b - 1) for a, b in zip(wd, iso))}


def check_rigid(rs):
    """a_anisotropic, undamped, with E and G scaled by f (stiff shaft) at speed 0 vs the
    analytic rigid rotor per plane: [[m, S], [S, J]] q'' + [[sum k, sum k z], [sum k z,
    sum k z^2]] q = 0, q = (u at z = 0, tilt), m, S, J = mass, first and second moment about
    z = 0 (shaft incl. its rotary inertia rho*I*L, disc incl. Id). The difference falls as 1/f
    (shaft flexibility) down to ~1e-6, where the conditioning of the stiff state matrix takes
    over (f >= 1e5)."""
    base = rotor_a()
    rho = STEEL["density"]
    sec = base["shaft_sections"][0]
    L, D = sec["length"], sec["outer_diameter"]
    A, area_moment = math.pi * D ** 2 / 4, math.pi * D ** 4 / 64
    out = {"what": "rigid-shaft limit (E,G x f, damping removed), speed 0: 4 lowest ROSS wd "
                   "vs analytic undamped rigid rotor; error ~ 1/f (shaft flexibility)"}
    for f in (1e2, 1e3, 1e4):
        desc = rotor_a()
        for m in desc["materials"].values():
            m["youngs_modulus"] *= f
            m["shear_modulus"] *= f
        for b in desc["bearings"]:
            b["coefficients"]["cxx"] = b["coefficients"]["cyy"] = 0.0
        rot = build_ross(desc, rs)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            mod = rot.run_modal(0.0, num_modes=NUM_MODES, sparse=False)
        wd = sorted(float(w) for w, s in zip(mod.wd, mod.shapes) if s.mode_type == "Lateral")[:4]
        disc = rot.disk_elements[0]
        zd = desc["discs"][0]["position"]
        mass = rho * A * L + disc.m
        S = rho * A * L ** 2 / 2 + disc.m * zd
        J = rho * A * L ** 3 / 3 + rho * area_moment * L + disc.m * zd ** 2 + disc.Id
        Mrb = np.array([[mass, S], [S, J]])
        ana = []
        for key in ("kxx", "kyy"):
            K = np.zeros((2, 2))
            for b in desc["bearings"]:
                z = desc["node_positions"][b["node"]]
                K += b["coefficients"][key] * np.array([[1, z], [z, z * z]])
            ana += [math.sqrt(x) for x in np.real(np.linalg.eigvals(np.linalg.solve(Mrb, K)))]
        ana = sorted(ana)
        out[f"factor_{f:g}"] = {"ross_wd": wd, "analytic_wn": ana,
                                "max_rel_diff": max(abs(a / b - 1) for a, b in zip(wd, ana))}
        out["max_rel_diff"] = out[f"factor_{f:g}"]["max_rel_diff"]
        out["simple_estimates"] = {"total_mass": mass,
                                   "sqrt(2*kxx/m)": math.sqrt(2 * 2e5 / mass),
                                   "sqrt(2*kyy/m)": math.sqrt(2 * 5e5 / mass)}
    return out


def check_housing_series(rs):
    """d_housing undamped with housing mass -> 1e-6 kg vs direct bearings with the series
    stiffness kb*ko/(kb+ko) per direction (speed 0 and 2000)."""
    d = rotor_d()
    for b in d["bearings"]:
        for k in ("cxx", "cyy"):
            b["coefficients"][k] = 0.0
    for p in d["point_masses"]:
        p["mx"] = p["my"] = p["mz"] = 1e-6
    r1 = build_ross(d, rs)
    s = rotor_d()
    kb = 5e6

    def ser(ko):  # bearing and O-ring in series
        return kb * ko / (kb + ko)
    s["bearings"] = [_brg("bearing_a", 1, ser(2e5), ser(3e5), 0.0, 0.0),
                     _brg("bearing_b", 19, ser(2e5), ser(3e5), 0.0, 0.0)]
    s["point_masses"] = []
    r2 = build_ross(s, rs)
    out = {"what": "housing mass -> 1e-6 kg, undamped: lowest 8 lateral wd equal those of "
                   "direct supports with series stiffness kb*ko/(kb+ko); the ~1e-6 residual is "
                   "the conditioning of the state matrix (housing mode at ~2e6 rad/s), not "
                   "physics (see d_housing_independent_assembly for the exact check)"}
    for sp in (0.0, 2000.0):
        a, b = _lat_wd(r1, sp), _lat_wd(r2, sp)
        out[f"speed_{sp:g}"] = {"housing_wd": a.tolist(), "series_wd": b.tolist(),
                                "max_rel_diff": float(np.max(np.abs(a / b - 1)))}
    return out


def check_housing_assembly(rs):
    """d_housing: ROSS's n_link / PointMass model vs an independent assembly: ROSS shaft+disc
    matrices (no bearings) + 2 housing DOFs (x, y) per housing, ball bearing kb on
    (u_shaft - u_housing), O-ring K, C from housing to ground; eigenvalues compared."""
    d = rotor_d()
    full = build_ross(d, rs)
    bare_desc = copy.deepcopy(d)
    bare_desc["bearings"], bare_desc["point_masses"] = [], []
    bare = build_ross(bare_desc, rs)
    n0 = bare.ndof
    nh = len(d["point_masses"])
    n = n0 + 2 * nh
    out = {"what": check_housing_assembly.__doc__.split("\n")[0] + " ...",
           "dof_layout": "independent model: shaft DOFs 0..125 as ROSS, housing h: x at "
                         "126+2h, y at 127+2h"}
    for sp in (0.0, 2000.0):
        M, K, C, G = (np.zeros((n, n)) for _ in range(4))
        M[:n0, :n0] = bare.M(sp)
        K[:n0, :n0] = bare.K(sp)
        C[:n0, :n0] = bare.C(sp)
        G[:n0, :n0] = bare.G()
        for h, p in enumerate(d["point_masses"]):
            hx = n0 + 2 * h
            M[hx, hx] += p["mx"]
            M[hx + 1, hx + 1] += p["my"]
            ball = next(b for b in d["bearings"] if b["n_link"] == p["node"])
            ring = next(b for b in d["bearings"] if b["node"] == p["node"])
            cb, cr = ball["coefficients"], ring["coefficients"]
            Kb = np.array([[cb["kxx"], cb["kxy"]], [cb["kyx"], cb["kyy"]]])
            Cb = np.array([[cb["cxx"], cb["cxy"]], [cb["cyx"], cb["cyy"]]])
            s = [6 * ball["node"], 6 * ball["node"] + 1]
            hh = [hx, hx + 1]
            for A, B in ((K, Kb), (C, Cb)):
                A[np.ix_(s, s)] += B
                A[np.ix_(hh, hh)] += B
                A[np.ix_(s, hh)] -= B
                A[np.ix_(hh, s)] -= B
            K[np.ix_(hh, hh)] += np.array([[cr["kxx"], cr["kxy"]], [cr["kyx"], cr["kyy"]]])
            C[np.ix_(hh, hh)] += np.array([[cr["cxx"], cr["cxy"]], [cr["cyx"], cr["cyy"]]])
        Z, unit = np.zeros((n, n)), np.eye(n)
        A = np.block([[Z, unit], [-np.linalg.solve(M, K), -np.linalg.solve(M, C + sp * G)]])
        ev = np.linalg.eigvals(A)
        ev = ev[(np.abs(ev) > 0.1) & (ev.imag > 0)]
        m = modal_at(full, sp, sparse_check=False)
        diffs = []
        for i in m["lowest_lateral_indices"]:
            lam = complex(*m["modes"][i]["eigenvalue"])
            diffs.append(float(np.min(np.abs(ev - lam)) / abs(lam)))
        out[f"speed_{sp:g}"] = {"max_rel_diff_eigenvalue": max(diffs)}
    return out


def check_tables_at_speed(rs):
    """c_speed_tables at 2500 rad/s (between table nodes) == the same rotor with constant
    coefficients equal to ROSS's interpolants at 2500: bearings are evaluated at spin speed."""
    d = rotor_c()
    rot = build_ross(d, rs)
    sp = 2500.0
    c = copy.deepcopy(d)
    for b, e in zip(c["bearings"], [next(x for x in rot.bearing_elements if x.tag == bb["name"])
                                    for bb in d["bearings"]]):
        b["coefficients"] = {k: float(getattr(e, f"{k}_interpolated")(sp))
                             for k in b["coefficients"]}
        b["frequency"] = None
    a = modal_at(rot, sp, sparse_check=False)
    b = modal_at(build_ross(c, rs), sp, sparse_check=False)
    ea = np.array([complex(*a["modes"][i]["eigenvalue"]) for i in a["lowest_lateral_indices"]])
    eb = np.array([complex(*b["modes"][i]["eigenvalue"]) for i in b["lowest_lateral_indices"]])
    return {"what": check_tables_at_speed.__doc__.split(":")[0],
            "max_rel_diff_eigenvalue": float(np.max(np.abs(ea - eb) / np.abs(ea)))}


def check_cross_sign(rs):
    """b0 vs the same rotor with q = 0 at speed 0: with kxy = +q, kyx = -q, forward modes lose
    damping, backward modes gain (force on rotor f = -K u, u = (x, y))."""
    d0 = rotor_b0()
    for b in d0["bearings"]:
        b["coefficients"]["kxy"] = b["coefficients"]["kyx"] = 0.0
    out = {}
    for name, d in (("q_0", d0), ("q_3e4", rotor_b0())):
        m = modal_at(build_ross(d, rs), 1000.0, sparse_check=False)
        out[name] = [(m["modes"][i]["wd"], m["modes"][i]["log_dec"], m["modes"][i]["whirl_ross"],
                      m["modes"][i]["forward_fraction"]) for i in m["lowest_lateral_indices"]]
    out["what"] = ("speed 1000 rad/s, (wd, log_dec, whirl_ross, forward_fraction) of the 8 "
                   "lowest lateral modes, without and with kxy = -kyx = 3e4")
    return out


def check_unbalance_convention(rs):
    """Time response (ROSS run_time_response, default = scipy lsim of the state space) started
    on the steady state Re([X; i w X]) with the time-domain unbalance force of
    Rotor.unbalance_force_over_time stays on x(t) = Re(X e^{i w t}): confirms the force
    Fx = m e w^2 cos(w t + phase), Fy = m e w^2 sin(w t + phase) and the e^{+i w t} convention."""
    desc = rotor_a()
    rot = build_ross(desc, rs)
    ub = desc["analysis"]["unbalance"]
    w = 1000.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        resp = rot.run_unbalance_response(ub["node"], ub["magnitude"], ub["phase"],
                                          frequency=[w])
    X = resp.forced_resp[:, 0]
    t = np.linspace(0.0, 8 * 2 * math.pi / w, 4001)
    F = rot.unbalance_force_over_time([ub["node"]], [ub["magnitude"]], [ub["phase"]], w, t)
    ic = np.concatenate([np.real(X), np.real(1j * w * X)])
    tr = rot.run_time_response(w, F.T, t, ic=ic)
    n = ub["node"]
    xs = np.real(np.outer(np.exp(1j * w * t), X[[6 * n, 6 * n + 1]]))
    err = np.max(np.abs(tr.yout[:, [6 * n, 6 * n + 1]] - xs)) / np.max(np.abs(xs))
    return {"what": "run_time_response(speed=1000, F=unbalance_force_over_time(...).T, t, "
                    "ic=steady state) vs Re(X e^{iwt}) at the disc node, 8 periods",
            "max_rel_diff": float(err)}


def check_bench_disc_rotor(rs):
    """bench_ross.py's disc_rotor at 10000 rpm: ROSS values printed in benchmarks/results.txt."""
    printed = [1018.629, 1043.225, 4414.721, 5045.379, 7879.972, 8756.489, 13074.311,
               13099.563]
    desc = rotor_disc_bench()
    m = modal_at(build_ross(desc, rs), desc["analysis"]["modal_speeds"][0], sparse_check=False)
    wd = m["lowest_lateral_wd"]
    return {"what": "disc_rotor.toml (bench_ross mapping) at 10000 rpm vs results.txt (3 dp)",
            "ross_wd": wd, "results_txt": printed,
            "max_abs_diff": max(abs(a - b) for a, b in zip(wd, printed)),
            "whirl_ross": m["lowest_lateral_whirl_ross"]}


# ----------------------------------------------------------------------------------------------


PITFALLS = [
    "run_modal defaults: num_modes=12, sparse=True -> ARPACK eigs(k=24, sigma=1, which='LM'), "
    "and only num_modes//2 = 6 frequencies are returned (wd = Im(lambda)[:num_modes//2]); "
    "with sparse=False all eigenvalues are computed but still only num_modes//2 returned; "
    "asking more than the number of Im>0 eigenvalues makes wd include Im<=0 entries",
    "ROSS is 6 DOF per node: axial and torsional modes appear in wd (mode_type 'Axial'/"
    "'Torsional', whirl 'None', log_dec ~ 0 exactly since nothing damps them): filter on "
    "mode_type == 'Lateral' before comparing or taking a least log dec",
    "eigenvalues with |lambda| <= 0.1 are silently dropped (rigid axial/torsional modes; also a "
    "genuine lateral mode that slow would vanish); real (overdamped) eigenvalues sort after "
    "all Im>0 ones and never appear in wd",
    "whirl_direction(): per shaft node, Forward if the y phase lags x (0 < arg(Y/X) < pi is "
    "Backward, exactly 0 or pi counts as Backward), mode Forward/Backward only if ALL shaft "
    "nodes agree, else Mixed; no amplitude threshold, so near-zero-amplitude nodes and "
    "planar (straight-line) orbits decide by round-off: at speed 0, degenerate isotropic pairs "
    "and all anisotropic modes get arbitrary labels; anisotropic rotors give 'Mixed' for "
    "nearly planar modes at any speed. Link/housing nodes are not included. Use "
    "forward_fraction (stored) for a robust split",
    "frequency-dependent coefficients: 2 points -> interp1d linear, 3 -> interp1d quadratic "
    "(both fill_value='extrapolate'); >= 4 points -> scipy UnivariateSpline(k=3) with the "
    "DEFAULT smoothing s = len(points): NOT an interpolant (residuals of O(1) in the "
    "coefficient's own units, i.e. ~1 N*s/m on a 100 N*s/m damping table), extrapolated "
    "with the end polynomials; exactly 4 points gives the interpolating cubic; tables sampled "
    "from polynomials of degree <= 3 are reproduced to round-off (used here)",
    "'frequency' of BearingElement is the rotor spin speed in run_modal/run_campbell/"
    "run_unbalance_response/run_freq_response (Rotor.A and transfer_matrix evaluate "
    "K(speed), C(speed)); in run_freq_response(free_free=True) they are evaluated at speed 0; "
    "a frequency array with >= 4 non-increasing entries makes the interpolant None silently",
    "Probe phase is a lag in (0, 2 pi] (arg 0 is reported as 2 pi); data_phase with "
    "Probe(n, 'major') returns the major-axis ORIENTATION angle (mod pi ambiguity, in "
    "[0, 2 pi)), not a phase",
    "PointMass(n, m) sets mx = my = mz = m; with only mx, my given mz = 0 -> singular M "
    "(la.solve fails); link node numbers must follow the last shaft node (21, 22, ...)",
    "units: plain floats are SI / rad/s; pint Quantities are converted by @check_units",
    "importing ross prints a REFPROP/CoolProp banner (ccp) to stdout/stderr from C",
]


def main():
    rs = _import_ross()
    import scipy
    # attach a tag-ordered bearing list (Rotor sorts bearing_elements by node)
    out = {
        "generator": "benchmarks/ross_general_references.py",
        "versions": {"ross": rs.__version__, "numpy": np.__version__, "scipy": scipy.__version__,
                     "python": platform.python_version()},
        "eigen_solver": {
            "call": f"Rotor.run_modal(speed, num_modes={NUM_MODES}, sparse={SPARSE})",
            "method": "scipy.linalg.eig of the 2*ndof state matrix A = [[0, I], "
                      "[-M^-1 K(speed), -M^-1 (C(speed) + speed*G)]] (full, no ARPACK); "
                      "eigenvalues with |lambda| <= 0.1 removed (rigid axial/torsional); "
                      "sorted by Rotor._index: Im>0 ascending first, then Im==0, then Im<0; "
                      "ROSS returns the first num_modes//2 (= wd > 0 part)",
            "n_store": N_STORE, "n_lateral": N_LATERAL,
            "bearing_coefficients_evaluated_at": "the spin speed (Rotor.A: frequency=speed)",
            "sparse_check": "each speed also solved with sparse=True (ARPACK, sigma=1) "
                            "for the lowest lateral modes"},
        "element_formulation": dict(ELEMENT_OPTIONS, dof_per_node=6,
                                    dof_order="x, y, z, alpha, beta, theta",
                                    tilt_convention="beta = dx/dz (rotation about +y), "
                                                    "alpha = -dy/dz (rotation about +x)",
                                    shear_coefficient="Cowper: 6(1+nu)(1+r^2)^2/((7+6nu)"
                                                      "(1+r^2)^2+(20+12nu)r^2), r = id/od",
                                    disc="DiskElement.from_geometry: m = rho*pi/4*(od^2-id^2)*w,"
                                         " Ip = m(od^2+id^2)/8, Id = Ip/2 + m w^2/12",
                                    axial_torsional="present in ROSS (mode_type Axial/"
                                                    "Torsional, whirl 'None'); no bearing kzz,"
                                                    " no torsional support: rigid modes "
                                                    "filtered"),
        "conventions": {
            "bearing_force": "force on rotor f = -K u - C u' - M u'', u = (x, y), "
                             "K = [[kxx, kxy], [kyx, kyy]] (BearingElement.K; added to the "
                             "global K at (x_n, y_n)); n_link: [[K, -K], [-K, K]] on "
                             "(rotor, link) x, y, z",
            "positive_kxy_negative_kyx": "destabilises forward whirl (tangential force +q r "
                                         "along forward whirl)",
            "whirl_direction": "forward = orbit turns from +x to +y (same sense as spin about +z)",
            "unbalance_force": "Fx = m e w^2 cos(w t + phase), Fy = m e w^2 sin(w t + phase); "
                               "complex amplitudes (e^{+i w t}): Fx = m e w^2 e^{i phase}, "
                               "Fy = -i Fx",
            "response_phase_ross": "Probe phase = 2 pi - mod(arg(X), 2 pi) in (0, 2 pi] "
                                   "(phase lag; 0 is reported as 2 pi), x(t) = |X| cos(w t - "
                                   "phase); x_phase_arg / y_phase_arg = arg(X) in (-pi, pi]",
            "major_minor": "semi-axes of the orbit (Orbit: sqrt of eig(T T^T)); also = |r+| +- "
                           "|r-| with r+ = (X + iY)/2, r- = (X - iY)/2 (forward_radius / "
                           "backward_radius); 'major_axis_angle_ross' is the orientation of "
                           "the major axis from +x (data_phase with Probe(n, 'major')), not "
                           "a phase",
            "forward_fraction": "sum_nodes |r+|^2 / sum_nodes (|r+|^2 + |r-|^2) of the "
                                "eigenvector (shaft nodes only); not a ROSS quantity",
        },
        "pitfalls": PITFALLS,
        "rotors": {},
        "results": {},
        "checks": {},
    }
    for desc in ROTORS:
        rot = build_ross(desc, rs)
        rot.bearing_elements_by_tag = [next(e for e in rot.bearing_elements if e.tag == b["name"])
                                       for b in desc["bearings"]]
        d = copy.deepcopy(desc)
        d["discs_computed"] = disc_data(rot, desc)
        d["ross_ndof"] = int(rot.ndof)
        d["ross_dof_global_index"] = {e.tag: {k: int(v) for k, v in e.dof_global_index.items()}
                                      for e in rot.bearing_elements + rot.point_mass_elements}
        out["rotors"][desc["name"]] = d
        res = {"modal": []}
        a = desc["analysis"]
        print(f"{desc['name']}: ndof {rot.ndof}", flush=True)
        for s in a["modal_speeds"]:
            m = modal_at(rot, s)
            res["modal"].append(m)
            print(f"  speed {s:7.1f}: wd {np.round(m['lowest_lateral_wd'], 2).tolist()}\n"
                  f"        log_dec {np.round(m['lowest_lateral_log_dec'], 4).tolist()}\n"
                  f"        whirl {m['lowest_lateral_whirl_ross']}  sparse diff "
                  f"{m['sparse_check']['max_rel_diff_wd_lowest_lateral']:.1e}", flush=True)
        if any(b["frequency"] is not None for b in desc["bearings"]):
            res["table_check"] = table_check(rot, desc, a["modal_speeds"]
                                             + a.get("response_speeds", []))
        if "onset" in a:
            res["onset"] = onset(rot, a["onset"]["bracket"], a["onset"]["rtol"])
            print(f"  onset {res['onset']['speed']!r} rad/s, mode wd "
                  f"{res['onset']['mode_at_onset']['wd']:.3f} "
                  f"{res['onset']['mode_at_onset']['whirl_ross']}", flush=True)
        if "unbalance" in a:
            res["unbalance_response"] = unbalance(rot, rs, a["unbalance"], a["response_nodes"],
                                                  a["response_speeds"])
        out["results"][desc["name"]] = res
    print("checks", flush=True)
    out["checks"]["a_zero_speed_plane_union"] = check_union(rs)
    out["checks"]["a_rigid_shaft_limit"] = check_rigid(rs)
    out["checks"]["d_housing_series_limit"] = check_housing_series(rs)
    out["checks"]["d_housing_independent_assembly"] = check_housing_assembly(rs)
    out["checks"]["c_tables_evaluated_at_spin_speed"] = check_tables_at_speed(rs)
    out["checks"]["cross_coupling_sign"] = check_cross_sign(rs)
    out["checks"]["unbalance_time_domain"] = check_unbalance_convention(rs)
    out["checks"]["disc_rotor_bench_isotropic"] = check_bench_disc_rotor(rs)
    for k, v in out["checks"].items():
        print(k, {kk: vv for kk, vv in v.items() if "max" in kk or kk.startswith("speed_")})
    if "--full" in sys.argv:
        with open(sys.argv[sys.argv.index("--full") + 1], "w") as fh:
            json.dump(out, fh, indent=1)
    with open(OUT, "w") as fh:
        json.dump(compact(out), fh, indent=1)
    print("wrote", OUT)


def compact(full):
    """What the tests compare with: the rotors, ROSS's lowest lateral modes per speed, the
    unbalance orbits, the onset; the conventions and versions that make them reproducible."""
    keep = {"generator": full["generator"], "versions": full["versions"],
            "eigen_solver": full["eigen_solver"], "conventions": full["conventions"],
            "rotors": full["rotors"], "results": {}}
    for name, result in full["results"].items():
        entry = {"modal": [{k: m[k] for k in ("speed", "lowest_lateral_wd",
                                                "lowest_lateral_log_dec",
                                                "lowest_lateral_whirl_ross")}
                           for m in result["modal"]]}
        if "unbalance_response" in result:
            u = result["unbalance_response"]
            entry["unbalance_response"] = {
                "speeds": u["speeds"],
                "nodes": {n: {k: v[k] for k in ("x_complex", "y_complex")}
                          for n, v in u["nodes"].items()}}
        if "onset" in result:
            o = result["onset"]
            entry["onset"] = {"speed": o["speed"], "bracket_final": o["bracket_final"],
                              "wd": o["mode_at_onset"]["wd"],
                              "whirl_ross": o["mode_at_onset"]["whirl_ross"]}
        keep["results"][name] = entry
    return keep


if __name__ == "__main__":
    main()
