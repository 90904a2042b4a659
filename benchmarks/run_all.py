"""Run the benchmarks of issue 6 in turn and write their tables to one file.

    python benchmarks/run_all.py [--out benchmarks/results.txt] [--samples 1000] [--quick]

bench_ross.py (skipped without ROSS: pip install -e '.[bench]'), bench_campbell_floor.py
(issue 11: where the general rotor's Campbell time goes; its ratios need ROSS), bench_scaling.py,
bench_coldstart.py, bench_montecarlo.py (--samples per worker count; --quick: 20 samples and
elements up to 160), bench_eccentric.py, bench_transient.py (issue 12: ROSS's time response,
the paper rotor's run-up, growth with elements). Each runs in its own interpreter; its output
is printed and collected.
"""
from __future__ import annotations

import argparse
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent


def main(argv=None):
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default=str(HERE / "results.txt"))
    parser.add_argument("--samples", type=int, default=1000)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args(argv)
    samples = 20 if args.quick else args.samples
    runs = [["bench_ross.py"],
            ["bench_campbell_floor.py"],
            ["bench_scaling.py"] + (["--elements", "20,40,80,160"] if args.quick else []),
            ["bench_coldstart.py"],
            ["bench_montecarlo.py", "--samples", str(samples)],
            ["bench_eccentric.py"],
            ["bench_transient.py"]]
    sections = []
    for run in runs:
        print(f"== {' '.join(run)}", flush=True)
        done = subprocess.run([sys.executable, str(HERE / run[0]), *run[1:]], cwd=HERE.parent,
                              capture_output=True, text=True)
        text = done.stdout + (f"\n(exit status {done.returncode})\n{done.stderr[-2000:]}"
                              if done.returncode else "")
        print(text, flush=True)
        sections.append(f"== {' '.join(run)}\n{text}")
    pathlib.Path(args.out).write_text("\n".join(sections))
    print(f"written: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
