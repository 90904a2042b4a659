"""The timing helpers of the benchmarks: the shortest of several wall times (the machines are
shared and noisy: the minimum is the least disturbed run; ratios are taken within one run)."""
import math
import time


def best_of(function, repeat=5):
    """The shortest of `repeat` wall times of function() [s]."""
    best = math.inf
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def interleaved(items, repeat=5):
    """{name: shortest wall time [s]} of `repeat` rounds in which every item runs once in turn:
    a burst of load on the shared machine then hits one round of every item, not all rounds
    of one. Wall time, not CPU time: with more than one BLAS thread, OpenBLAS's waiting
    threads count as CPU time of small solves (bench_campbell_floor.py measured twice the CPU
    time with 2 threads)."""
    best = dict.fromkeys(items, math.inf)
    for _ in range(repeat):
        for name, function in items.items():
            start = time.perf_counter()
            function()
            best[name] = min(best[name], time.perf_counter() - start)
    return best
