"""Fit a sliding transient (static hold, then sliding) for the film's modulus and
mobility with the numerical model (MODEL.md §7–§8).

    python examples/python/fit_sliding.py [output.png]

A synthetic run stands in for a measurement: 5 s of static contact then 60 s of
sliding at 45 µm/s on a film 30 % stiffer and 50 % more permeable than the paper's
PDMA, 0.5 µm of noise on a(t). The fit starts from the PDMA values and recovers the
truth within its 95 % intervals.
"""

import os
import sys

import matplotlib

if "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import poroslide as ps

pdma = ps.Film.pdma()
truth = ps.Film(thickness=pdma.thickness, modulus=1.3 * pdma.modulus, mobility=1.5 * pdma.mobility)
contact = ps.Contact(truth, radius="25.9mm", load="200mN")
data = ps.synth_sliding(contact, velocity="45um/s", static_time="5s", duration="60s", points=120, noise="0.5um", seed=3)

fit = ps.fit_sliding(
    data.t, data.a, load="200mN", radius="25.9mm", thickness="1.5um", velocity="45um/s", static_time="5s"
)
for name in fit.param_names:
    lo, hi = fit.ci95[name]
    true = {"modulus": truth.modulus, "mobility": truth.mobility}.get(name)
    inside = "" if true is None else ("  truth inside" if lo <= true <= hi else "  TRUTH OUTSIDE")
    print(f"{name:>10} = {fit.params[name]:.5g} ± {fit.stderr[name]:.2g} {fit.units[name]}  (95 %: {lo:.4g} … {hi:.4g}){inside}")
print(f"termination: {fit.termination}, {fit.iterations} iterations, {fit.evaluations} evaluations")

r = fit.residuals
fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
ax.plot(data.t, data.a * 1e6, ".", ms=3, label="data (synthetic)")
ax.plot(r["x"], np.asarray(r["fitted"]) * 1e6, "-", label="numerical model, fitted E and κ")
ax.set(xlabel="sliding time $t_{sli}$ (s)", ylabel="contact radius a (µm)", title="sliding fit at 45 µm/s after a 5 s hold")
ax.legend()
out = sys.argv[1] if len(sys.argv) > 1 else "fit_sliding.png"
fig.savefig(out, dpi=150)
print(f"wrote {out}")
