"""Overhead of the Python package over the Rust library (its targets in docs/performance.md).

Run after `pip install ./crates/poroslide-py` in a quiet machine:

    python crates/poroslide-py/benches/bench_python.py

and compare with the Rust criterion benches of the same work:

    cargo bench -p poroslide --bench numerical -- 'steady_nohint_pe6|steady_sweep_10000'
    RAYON_NUM_THREADS=1 cargo bench -p poroslide --bench fitting -- 'indentation fit'

Targets: a scalar ps.steady(6.0) at most 5 µs above `steady_nohint_pe6` (the same
solve on a ready model); ps.steady over 10 000 Pe0 values within 10 % of
`steady_sweep_10000_pe0.5-15`; a fit's overhead under 1 % of the Rust fit.
Timing is the median of repeated runs (time.perf_counter), after warm-up.
"""

from __future__ import annotations

import statistics
import time
from typing import Callable

import numpy as np

import poroslide as ps


def median_time(f: Callable[[], object], repeat: int, number: int) -> float:
    f()
    runs = []
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(number):
            f()
        runs.append((time.perf_counter() - t) / number)
    return statistics.median(runs)


def main() -> None:
    scalar = median_time(lambda: ps.steady(6.0), repeat=15, number=2000)
    print(f"ps.steady(6.0)                      {scalar * 1e6:8.2f} µs per call")
    grid = np.linspace(0.5, 15, 10_000)
    sweep = median_time(lambda: ps.steady(grid), repeat=15, number=1)
    print(f"ps.steady(linspace(0.5, 15, 10000)) {sweep * 1e3:8.2f} ms")
    # the data of the Rust bench "indentation fit, 1000 points" (benches/fitting.rs):
    # t = 60 s * i/1000, i = 1..1000, 0.5 µm of noise, seed 7
    data = ps.synth_indentation(duration="60s", points=1000, noise="0.5um", seed=7)
    t, a = data.t, data.a
    fit = median_time(
        lambda: ps.fit_indentation(t, a, load=0.2, radius=25.9e-3, thickness=1.5e-6),
        repeat=15,
        number=20,
    )
    print(f"ps.fit_indentation, 1000 points     {fit * 1e3:8.3f} ms")


if __name__ == "__main__":
    main()
