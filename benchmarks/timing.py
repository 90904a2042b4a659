"""The one timing helper of the benchmarks: the shortest of several wall times (the machines are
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
