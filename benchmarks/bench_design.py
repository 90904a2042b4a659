"""Time of the design NLPs by phase (start analysis, NLP build, IPOPT, re-checks).

    python benchmarks/bench_design.py

Ratios are against the IPOPT phase of the same run; absolute times vary +-50 % on shared
machines. Target (issue 4): a three-variable design NLP on the paper rotor under 2 s.
"""
import sys
from pathlib import Path

import rotor_opt as ro
from rotor_opt.design import optimize

ROOT = Path(__file__).resolve().parent.parent


def main(files=("problems/motor_rotor.toml", "problems/paper_rotor.toml")):
    print(f"{'problem':28} {'vars':>4} {'iter':>5} {'start s':>8} {'build s':>8} {'ipopt s':>8} "
          f"{'checks s':>8} {'total s':>8} {'objective':>14}")
    for name in files:
        path = ROOT / name
        if not path.exists():
            continue
        problem = ro.load_problem(path)
        if "design" not in problem.extra:
            continue
        result = optimize(problem)
        t = result.timings
        print(f"{path.name:28} {len(result.variables):4d} {result.iterations:5d} "
              f"{t['initial_analysis']:8.3f} {t['build']:8.3f} {t['ipopt']:8.3f} "
              f"{t['checks']:8.3f} {t['total']:8.3f} {result.objective:14.6g}")


if __name__ == "__main__":
    main(*([sys.argv[1:]] if len(sys.argv) > 1 else []))
