"""Results, errors and settings of the design NLPs (rotor_opt.design)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..errors import RotorOptError

IPOPT_OPTIONS = {"ipopt.tol": 1e-8, "ipopt.max_iter": 200, "ipopt.print_level": 0,
                 "ipopt.hessian_approximation": "exact", "print_time": False,
                 "ipopt.sb": "yes"}

# Whirls of the modes whose 1X crossings count as critical speeds. An isotropic rotor's
# unbalance (a forward rotating force) excites only forward whirl: a circular backward mode is
# orthogonal to it. On anisotropic supports (the real form) every mode is elliptic, the sum of a
# forward and a backward circle, and the forward circle takes the unbalance: the lower planar
# mode of a rotor on supports kxx != kyy is a 1X critical speed whatever its whirl label
# (forward, mixed or backward elliptic; docs/design.md).
UNBALANCE_WHIRLS = {"complex": ("forward",), "real": ("forward", "backward", "mixed")}
ACTIVE_TOLERANCE = 1e-5  # scaled constraint distance under which a limit counts as active

# Modes whose frequency is at most this multiple of the operating speed are "in the operating
# range": the log-dec limit applies to the least stable of them (API 684 style).
LOG_DEC_RANGE = 2.0
# A restart adds the modes the re-checks find beyond these (relative) tolerances of the NLP's
# values: its eigen equations hold to ~1e-7 relative (IPOPT tol 1e-8 on scaled rows), the
# bisection to 1e-9.
SWITCH_TOLERANCE = 1e-5
MAX_MODE_RESTARTS = 3
# Bands: at most this many critical speeds have both sides of the operating speed tried (2^n
# solves); beyond it only the start's side (said in the result).
MAX_BAND_CRITICALS = 4
# IPOPT's Hessian with a run-up constraint (design.run_up): "exact" differentiates the
# integration twice, "limited-memory" (L-BFGS) only once (docs/design.md: measured).
RUN_UP_HESSIAN = "limited-memory"


class InfeasibleDesign(RotorOptError):
    """IPOPT found the constraint set infeasible."""


@dataclass(frozen=True)
class ActiveConstraint:
    """A limit active at the optimum and d(objective)/d(limit) (report units per limit unit)."""
    name: str
    limit: float  # in the problem's SI unit
    unit: str
    sensitivity: float  # d(objective)/d(limit), objective in its report unit per limit unit


@dataclass(frozen=True)
class DesignResult:
    """The optimum of a design NLP: status, variables, objective before and after, active limits,
    numeric re-checks and timings."""
    status: str  # IPOPT's return status
    success: bool
    variables: dict  # name -> optimum (SI)
    initial_variables: dict
    objective: float  # in report units (rpm for the onset speed, W for the power loss)
    initial_objective: float
    objective_name: str
    active_constraints: tuple
    iterations: int
    kkt_residual: float
    checks: dict = field(default_factory=dict)  # full numeric re-checks at the optimum
    checks_onset: float | None = None  # the NLP's onset speed [rad/s], when it has one
    timings: dict = field(default_factory=dict)  # seconds: start analysis, build, ipopt, checks
    design: np.ndarray | None = None  # the optimum as a parameter vector of the design model
    # False when the re-checks still find a mode the NLP does not hold within its limits after
    # MAX_MODE_RESTARTS restarts (checks["unresolved_mode_switch"] says which)
    verified: bool = True
    # every band solved (the side of the operating speed each critical speed takes): dicts
    # with sides, status, objective, variables, active limits, verified, reason
    bands: tuple = ()
    # [design.robust]: per quantity the nominal value, the first-order sigma and k at the
    # optimum (SI: rad/s, K, W), and the fixed sample set's check (design.robust.sample_check)
    robust: dict = field(default_factory=dict)

    def as_dict(self):
        """Plain data for JSON."""
        return {"status": self.status, "success": self.success, "variables": self.variables,
                "initial_variables": self.initial_variables, "objective": self.objective,
                "initial_objective": self.initial_objective, "objective_name": self.objective_name,
                "active_constraints": [a.__dict__ for a in self.active_constraints],
                "iterations": self.iterations, "kkt_residual": self.kkt_residual,
                "checks": self.checks, "verified": self.verified, "bands": list(self.bands),
                "robust": self.robust,
                "timings_s": self.timings}

