"""rotor_opt: coupled rotordynamic, fluid and thermal analysis and optimal design of high-speed
micro rotors in a moderate annular gap.

The curated public API. Plot functions live beside the analyses and import matplotlib lazily.
"""
# ruff: noqa: E402 - the BLAS thread defaults below must be set before numpy is imported
import os as _os
import sys as _sys

# The matrices of a rotor are small and dense: BLAS threads only contend for the cores. Measured
# on a loaded 2-core machine: a 116 x 116 complex eigen solve takes 0.029 s with one OpenBLAS
# thread and 1.48 s with its default threads. A value the user has set wins
# (docs/performance.md). The variables act on BLAS libraries loaded after this point; one that
# is already loaded (numpy imported before rotor_opt) is limited through threadpoolctl.
_USER_THREADS = "OPENBLAS_NUM_THREADS" in _os.environ or "OMP_NUM_THREADS" in _os.environ
_os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
_os.environ.setdefault("OMP_NUM_THREADS", "1")
if not _USER_THREADS and "numpy" in _sys.modules:
    import threadpoolctl as _threadpoolctl

    _threadpoolctl.threadpool_limits(1, user_api="blas")
from .campbell import CampbellResult, CriticalSpeed, campbell
from .design import DesignResult, InfeasibleDesign, optimize
from .eigenpair import eigenpair_solver, eigenvalue_sensitivity
from .errors import ConvergenceError, ProblemError, RotorOptError
from .io import load_problem, problem_from_dict, shipped_problem
from .io.ross import RossImport, read_ross, to_ross
from .modal import ModalResult, Mode, modal_analysis
from .matrices import Matrices
from .model import RotorModel, build_model
from .plots import plot_campbell, plot_mode_shapes, plot_steady_sweep, plot_unbalance
from .response import UnbalanceResult, unbalance_response
from .onset import OnsetResult, onset_speed, onset_speed_function
from .stability import StabilityMap, onset_speed_bisection, stability_map, stability_model
from .plots import plot_stability_map
from .specs import GapSpec, ThermalSpec
from .thermal import ThermalState, solve_steady_state
from .units import rad_s, rpm

__version__ = "0.1.0"

__all__ = [
    "CampbellResult", "ConvergenceError", "CriticalSpeed", "ModalResult", "Mode", "ProblemError",
    "Matrices", "RotorModel", "RotorOptError", "UnbalanceResult", "build_model", "campbell",
    "eigenpair_solver", "eigenvalue_sensitivity", "load_problem", "modal_analysis",
    "plot_campbell", "plot_mode_shapes", "plot_unbalance", "problem_from_dict", "rad_s", "rpm",
    "shipped_problem",
    "unbalance_response",
    "OnsetResult", "StabilityMap", "onset_speed", "onset_speed_bisection", "onset_speed_function",
    "plot_stability_map", "stability_map", "stability_model",
    "DesignResult", "InfeasibleDesign", "optimize",
    "GapSpec", "ThermalSpec", "ThermalState", "solve_steady_state", "plot_steady_sweep",
    "RossImport", "read_ross", "to_ross",
]
