"""Parameter sweeps and Monte Carlo studies on Dask distributed (`rotor-opt sweep`,
`rotor-opt montecarlo`; picked up by rotor_opt.cli through LAYERS). Usage: docs/sweeps.md.

A study is one problem, a few named model parameters (each a '<component>.<field>' target or a
tied group: `support_stiffness`, `support_damping`, `clearance`) and a list of samples (index,
parameter values). Each sample gives, in one row of a CSV table:

* the forward critical speeds (1X crossings of the Campbell diagram over the speed range),
* the onset speed of instability that `stability_map` reports (`stability.first_onset`;
  empty when stable),
* the gap temperature and friction power at the operating speed (confined rotors).

The samples run as Dask tasks: on a `LocalCluster` of N worker processes, or unchanged on an
existing cluster (`--scheduler ADDRESS`). Each worker builds the CasADi model once (cached by the
study's key) and reuses it. A sample that fails (ConvergenceError or anything else) is a row
with status "failed" and its reason, never dropped. Rows are appended to the CSV as they finish
(flushed), so an interrupted run resumes with `--resume`: the rows present are kept and only
the missing indices are computed. Monte Carlo values depend on (seed, index) only
(`numpy.random.default_rng([seed, index])`), so a resumed run draws the same values; the file is
rewritten sorted by index at the end of a complete run.
"""
from __future__ import annotations

import csv
import hashlib
import itertools
import json
import math
import os
import sys
import time
from dataclasses import dataclass, field

import numpy as np

# Tied groups of targets accepted as a parameter NAME, and the unit kind of their values.
TIED_KINDS = {"support_stiffness": "stiffness", "support_damping": "damping",
              "clearance": "length"}
DEFAULT_SPEED_COUNT = 21  # grid of the speed range when neither the file nor --speeds gives one
RESULT_COLUMNS = ("status", "reason", "first_critical_speed_rpm", "forward_critical_speeds_rpm",
                  "stability", "onset_speed_rpm", "onset_whirl", "onset_frequency_rad_s",
                  "gap_temperature_K", "power_loss_W")


def tied_targets(problem, name):
    """Targets of a parameter NAME: a tied group, or the '<component>.<field>' itself."""
    from .errors import ProblemError

    if name == "support_stiffness":
        targets = [f"{s.name}.stiffness" for s in problem.supports]
    elif name == "support_damping":
        targets = [f"{s.name}.damping" for s in problem.supports]
    elif name == "clearance":
        targets = [f"{c.name}.clearance" for c in problem.confinements]
    elif "." in name:
        targets = [name]
    else:
        raise ProblemError(problem.source, name, "not a parameter: use '<component>.<field>' or "
                           "one of " + ", ".join(TIED_KINDS))
    if not targets:
        raise ProblemError(problem.source, name, "the problem has nothing to tie for this name")
    return targets


def _kind_of(name):
    from .io.design import FIELD_KINDS

    return TIED_KINDS.get(name) or FIELD_KINDS.get(name.partition(".")[2])


@dataclass(frozen=True)
class Study:
    """Everything a worker needs, picklable: the raw problem data, not a built model."""

    data: dict  # the problem file as parsed TOML
    source: str
    names: tuple  # parameter names (CSV columns)
    targets: tuple  # per name, the tuple of targets tied to it
    speeds: tuple  # (start, stop, count) of the speed range, rad/s
    operating_speed: float  # rad/s, gap state
    n_modes: int = 4
    coupling: str | None = None
    key: str = field(default="", compare=False)

    def with_key(self):
        text = json.dumps([self.data, self.source, self.names, self.targets, self.speeds,
                           self.operating_speed, self.n_modes, self.coupling], sort_keys=True,
                          default=str)
        return Study(**{**self.__dict__, "key": hashlib.sha256(text.encode()).hexdigest()})


def make_study(path, names=None, speeds=None, operating_speed=None, n_modes=4, coupling=None,
               montecarlo=False):
    """(problem, Study) of the problem file `path` with parameters `names` (each resolved to
    its targets by `tied_targets`), or with montecarlo=True those of its [montecarlo] table.

    speeds: (start, stop, count) rad/s; default: [montecarlo] speed_range, analysis.speeds,
    else 0 to 3 x the operating speed. operating_speed: rad/s; default [montecarlo]
    operating_speed, else analysis.speed.
    """
    import tomllib

    from .errors import ProblemError
    from .io import problem_from_dict

    with open(path, "rb") as stream:
        try:
            data = tomllib.load(stream)
        except tomllib.TOMLDecodeError as exc:
            raise ProblemError(path, "", f"not valid TOML: {exc}") from None
    problem = problem_from_dict(data, source=str(path))
    spec = problem.extra.get("montecarlo")
    if montecarlo:
        if spec is None:
            raise ProblemError(path, "montecarlo", "the problem has no [montecarlo] table")
        names = [v.name for v in spec.variables]
        targets = tuple(tuple(v.targets) for v in spec.variables)
    else:
        targets = tuple(tuple(tied_targets(problem, name)) for name in names)
    if operating_speed is None:
        operating_speed = (spec.operating_speed if spec is not None and spec.operating_speed
                           else problem.analysis.speed)
    if speeds is None:
        if spec is not None and spec.speed_range is not None:
            speeds = spec.speed_range
        elif problem.analysis.speeds is not None:
            speeds = problem.analysis.speeds
        else:
            top = 3 * operating_speed if operating_speed > 0 else None
            if top is None:
                raise ProblemError(path, "analysis.speeds", "no speed range: give --speeds")
            speeds = (0.0, top, DEFAULT_SPEED_COUNT)
    # Build the model once here: an invalid parameter name fails now, not in every sample.
    from .model import build_model

    build_model(problem, {n: list(t) for n, t in zip(names, targets)}, coupling=coupling)
    return problem, Study(data=data, source=str(path), names=tuple(names), targets=targets,
                          speeds=tuple(float(s) for s in speeds[:2]) + (int(speeds[2]),),
                          operating_speed=float(operating_speed), n_modes=n_modes,
                          coupling=coupling).with_key()


# ---------------------------------------------------------------------------------------------
# Samples


def grid_samples(grids):
    """[(index, values)] of the Cartesian product of `grids` [(name, array)], last fastest."""
    return [(i, tuple(float(v) for v in values))
            for i, values in enumerate(itertools.product(*(g for _, g in grids)))]


def sample_values(spec, seed, index):
    """The values of Monte Carlo sample `index` (SI, in the order of spec.variables).

    Depends on (seed, index) only: one generator per sample, one uniform draw per variable,
    mapped by the inverse CDF (a truncated normal stays within [lower, upper]).
    """
    from scipy.special import ndtr, ndtri

    rng = np.random.default_rng([int(seed), int(index)])
    values = []
    for variable in spec.variables:
        u = rng.random()
        if variable.distribution == "uniform":
            values.append(float(variable.lower + u * (variable.upper - variable.lower)))
            continue
        a = 0.0 if variable.lower is None else ndtr((variable.lower - variable.mean) / variable.std)
        b = 1.0 if variable.upper is None else ndtr((variable.upper - variable.mean) / variable.std)
        x = variable.mean + variable.std * float(ndtri(a + u * (b - a)))
        if variable.lower is not None:
            x = max(x, variable.lower)
        if variable.upper is not None:
            x = min(x, variable.upper)
        values.append(float(x))
    return tuple(values)


def montecarlo_samples(spec, seed, count):
    return [(i, sample_values(spec, seed, i)) for i in range(count)]


# ---------------------------------------------------------------------------------------------
# One sample (runs on a worker)

_MODELS = {}  # study key -> (problem, model), per worker process


def _model(study):
    entry = _MODELS.get(study.key)
    if entry is None:
        from .io import problem_from_dict
        from .model import build_model

        problem = problem_from_dict(study.data, source=study.source)
        model = build_model(problem, dict(zip(study.names, [list(t) for t in study.targets])),
                            coupling=study.coupling)
        entry = _MODELS[study.key] = (problem, model)
    return entry


def evaluate(study, values):
    """The result columns of one sample (raises on failure; `evaluate_sample` records it).

    Critical speeds from `campbell` (reduced path); the onset of instability that
    `stability_map` reports, from `stability.first_onset` (eigenvalues up to the map's bracket,
    the implicit onset solve, bisection where its checks fail; docs/sweeps.md).
    """
    from .campbell import campbell
    from .stability import first_onset
    from .units import rpm

    _, model = _model(study)
    p = model.parameter_vector(dict(zip(study.names, values)))
    start, stop, count = study.speeds
    speeds = np.linspace(start, stop, count)
    stability, onset = first_onset(model, speeds, p)
    diagram = campbell(model, speeds, n_modes=study.n_modes, parameters=p)
    critical = sorted(c.speed_rad_s for c in diagram.critical_speeds if c.whirl == "forward")
    row = {"status": "ok", "reason": "",
           "first_critical_speed_rpm": rpm(critical[0]) if critical else None,
           "forward_critical_speeds_rpm": ";".join(repr(float(rpm(c))) for c in critical),
           "stability": stability}
    if onset is not None:
        row.update(onset_speed_rpm=onset.speed_rpm, onset_whirl=onset.whirl,
                   onset_frequency_rad_s=onset.frequency_rad_s)
    state = model.gap_state(study.operating_speed, p)
    if state is not None:
        row.update(gap_temperature_K=state["gap_temperature"], power_loss_W=state["power_loss"])
    return row


def evaluate_sample(study, index, values):
    """One CSV row: the sample's index and values and its results, or status 'failed' with
    the reason (exception type and message). Never raises for a failing sample."""
    row = {"index": index, **dict(zip(study.names, values))}
    try:
        row.update(evaluate(study, values))
    except Exception as exc:  # noqa: BLE001 - every failure is recorded, none is dropped
        row.update(status="failed", reason=f"{type(exc).__name__}: {exc}".replace("\n", " "))
    return row


# ---------------------------------------------------------------------------------------------
# Running a study: CSV with resume, Dask


@dataclass
class StudyResult:
    columns: tuple
    rows: list  # dicts of strings, sorted by index (as in the CSV)
    computed: list = field(default_factory=list)  # indices computed by this run
    elapsed_s: float = 0.0

    def column(self, name, status="ok"):
        """Floats of a column over the rows with `status` (None for empty cells)."""
        return [None if r[name] == "" else float(r[name]) for r in self.rows
                if status is None or r["status"] == status]


def _cell(value):
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ""
    if isinstance(value, (np.floating, np.integer)):
        return _cell(value.item())
    return str(value)


def _read_csv(path):
    with open(path, newline="") as stream:
        reader = csv.DictReader(stream)
        return tuple(reader.fieldnames or ()), list(reader)


def _write_sorted(path, columns, rows):
    rows = sorted(rows, key=lambda r: int(r["index"]))
    temporary = f"{path}.tmp"
    with open(temporary, "w", newline="") as stream:
        writer = csv.DictWriter(stream, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    os.replace(temporary, path)
    return rows


def open_client(scheduler=None, workers=None, processes=True):
    """(client, cluster): an existing scheduler's client, else a LocalCluster of `workers`
    single-threaded workers (cluster is None for an existing scheduler)."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    cluster = LocalCluster(n_workers=workers or 1, threads_per_worker=1, processes=processes,
                           dashboard_address=":0")
    return Client(cluster), cluster


def run_study(study, samples, out=None, *, seed=None, resume=False, client=None, scheduler=None,
              workers=None, processes=True, progress=True) -> StudyResult:
    """Evaluate `samples` [(index, values)] on Dask; rows go to `out` (CSV) as they finish.

    resume: keep the rows already in `out` (their values must equal the samples', i.e. the
    same seed or grid) and compute only the missing indices. client: an existing
    dask.distributed Client; else one on `scheduler`, else a LocalCluster of `workers`.
    """
    from .errors import ProblemError

    columns = ("index", "seed", *study.names, *RESULT_COLUMNS)
    expected = {i: v for i, v in samples}
    done = {}
    if out and resume and os.path.exists(out):
        header, rows = _read_csv(out)
        if tuple(header) != columns:
            raise ProblemError(out, "", f"--resume: the columns {list(header)} are not those of "
                               f"this study {list(columns)}")
        for row in rows:
            index = int(row["index"])
            values = expected.get(index)
            same = values is not None and all(row[n] == _cell(v) for n, v in
                                              zip(study.names, values))
            if not same or row["seed"] != _cell(seed):
                raise ProblemError(out, f"index {index}", "--resume: this row's values are not "
                                   "this study's sample (another seed, grid or sample count)")
            done[index] = row
    pending = [(i, v) for i, v in samples if i not in done]
    started = time.perf_counter()
    stream = None
    if out:
        stream = open(out, "a" if done else "w", newline="")
        writer = csv.DictWriter(stream, fieldnames=columns)
        if not done:
            writer.writeheader()
            stream.flush()
    new_rows, computed, failed = [], [], 0
    own = None
    try:
        if pending:
            if client is None:
                client, cluster = open_client(scheduler, workers, processes)
                own = (client, cluster)
            from dask.distributed import as_completed

            shared = client.scatter(study, broadcast=True, hash=False)
            futures = client.map(evaluate_sample, [shared] * len(pending),
                                 [i for i, _ in pending], [v for _, v in pending], pure=False)
            where = {f.key: (i, v) for f, (i, v) in zip(futures, pending)}
            for count, future in enumerate(as_completed(futures), 1):
                try:
                    row = future.result()
                except Exception as exc:  # noqa: BLE001 - a lost worker, a killed task
                    index, values = where[future.key]
                    row = {"index": index, **dict(zip(study.names, values)), "status": "failed",
                           "reason": f"{type(exc).__name__}: {exc}".replace("\n", " ")}
                row = {c: _cell(row.get(c, seed if c == "seed" else None)) for c in columns}
                failed += row["status"] != "ok"
                new_rows.append(row)
                computed.append(int(row["index"]))
                if stream is not None:
                    writer.writerow(row)
                    stream.flush()
                if progress:
                    rate = count / max(time.perf_counter() - started, 1e-9)
                    print(f"\r{count}/{len(pending)} samples ({failed} failed, "
                          f"{rate:.2f}/s)", end="", file=sys.stderr, flush=True)
                future.release()
            if progress:
                print(file=sys.stderr)
    finally:
        if stream is not None:
            stream.close()
        if own is not None:
            own[0].close()
            if own[1] is not None:
                own[1].close()
    rows = list(done.values()) + new_rows
    if out:
        rows = _write_sorted(out, columns, rows)
    else:
        rows = sorted(rows, key=lambda r: int(r["index"]))
    return StudyResult(columns=columns, rows=rows, computed=computed,
                       elapsed_s=time.perf_counter() - started)


# ---------------------------------------------------------------------------------------------
# Command line


def parse_grid(text, problem=None):
    """'NAME=START:STOP:COUNT' -> (NAME, values in SI); START/STOP may carry units."""
    from .errors import ProblemError
    from .units import UnitError, to_si

    name, _, spec = text.partition("=")
    parts = spec.split(":")
    if not name or len(parts) != 3:
        raise ProblemError("--grid", None, f"expected NAME=START:STOP:COUNT (e.g. "
                           f"clearance=0.3mm:0.8mm:6), got {text!r}")
    kind = _kind_of(name)
    try:
        bounds = []
        for part in parts[:2]:
            try:
                bounds.append(float(part))
            except ValueError:
                if kind is None:
                    raise UnitError(f"no unit kind known for {name!r}; give SI numbers")
                bounds.append(to_si(part, kind))
        count = int(parts[2])
    except (ValueError, UnitError) as exc:
        raise ProblemError("--grid", name, f"{text!r}: {exc}") from None
    if count < 1:
        raise ProblemError("--grid", name, f"COUNT must be >= 1, got {count}")
    return name, np.linspace(bounds[0], bounds[1], count)


def _speeds_option(args):
    if not args.speeds:
        return None
    from .cli import parse_speeds

    grid = parse_speeds(args.speeds)
    return (float(grid[0]), float(grid[-1]), len(grid))


def _summary(result, study):
    ok = [r for r in result.rows if r["status"] == "ok"]
    failed = len(result.rows) - len(ok)
    onsets = [float(r["onset_speed_rpm"]) for r in ok if r["onset_speed_rpm"]]
    print(f"{len(result.rows)} samples ({len(result.computed)} computed in this run, "
          f"{result.elapsed_s:.1f} s), {failed} failed, {len(onsets)} with an onset of "
          f"instability below {study.speeds[1] * 30 / math.pi:.0f} rpm")
    if onsets:
        print(f"onset speed rpm: min {min(onsets):.1f}, median {np.median(onsets):.1f}, "
              f"max {max(onsets):.1f}")
    for row in result.rows:
        if row["status"] != "ok":
            print(f"  sample {row['index']}: {row['reason']}")


def run_sweep(args):
    from .units import rad_s

    grids = [parse_grid(g) for g in args.grid]
    _, study = make_study(args.problem, [n for n, _ in grids], _speeds_option(args),
                          None if args.speed is None else rad_s(args.speed), args.modes,
                          args.coupling)
    result = run_study(study, grid_samples(grids), args.out, resume=args.resume,
                       scheduler=args.scheduler, workers=args.workers)
    _summary(result, study)
    _plots(args, result, study)


def run_montecarlo(args):
    from .units import rad_s

    problem, study = make_study(args.problem, None, _speeds_option(args),
                                None if args.speed is None else rad_s(args.speed), args.modes,
                                args.coupling, montecarlo=True)
    spec = problem.extra["montecarlo"]
    seed = spec.seed if args.seed is None else args.seed
    result = run_study(study, montecarlo_samples(spec, seed, args.samples), args.out,
                       seed=seed, resume=args.resume, scheduler=args.scheduler,
                       workers=args.workers)
    _summary(result, study)
    _plots(args, result, study)


def _plots(args, result, study):
    if not args.plot:
        return
    from .plots import save
    from .sweep_plots import plot_sweep_summary

    save(plot_sweep_summary(result, x="clearance" if "clearance" in study.names
                            else study.names[0]), args.plot)


def _common(parser):
    parser.add_argument("problem")
    parser.add_argument("--speed", type=float, help="operating speed in rpm for the gap state "
                        "(default: [montecarlo] operating_speed, else analysis.speed)")
    parser.add_argument("--speeds", help="START:STOP:COUNT in rpm: the speed range of the "
                        "critical speeds and the stability map (default: [montecarlo] "
                        "speed_range, else analysis.speeds)")
    parser.add_argument("--modes", type=int, default=4, help="branches per whirl direction")
    parser.add_argument("--out", help="CSV table, written as samples finish")
    parser.add_argument("--resume", action="store_true",
                        help="keep the rows already in --out and compute only the missing ones")
    parser.add_argument("--scheduler", help="address of an existing Dask scheduler")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="worker processes of the local cluster (default: all cores)")
    parser.add_argument("--plot", help="summary plot (PNG): onset-speed histogram and scatter")
    parser.add_argument("--coupling", choices=("thermal", "isothermal", "dry"),
                        help="fluid/thermal coupling (default: thermal when confined)")


def add_subcommands(subparsers):
    sweep = subparsers.add_parser("sweep", help="grid sweep of model parameters on Dask")
    sweep.add_argument("--grid", action="append", required=True,
                       help="NAME=START:STOP:COUNT (SI numbers or with units), repeatable; NAME "
                            "'<component>.<field>' or support_stiffness, support_damping, "
                            "clearance")
    _common(sweep)
    sweep.set_defaults(run=run_sweep)
    mc = subparsers.add_parser("montecarlo",
                               help="Monte Carlo over the problem's [montecarlo] distributions")
    mc.add_argument("--samples", type=int, required=True)
    mc.add_argument("--seed", type=int, help="default: [montecarlo] seed, else 0")
    _common(mc)
    mc.set_defaults(run=run_montecarlo)
