"""Fit an indentation curve a(t) for the film's modulus and permeability (MODEL.md §5).

    python examples/python/fit_indentation.py [output.png]

Makes a synthetic measurement (the indentation law P30 on the PDMA film plus 0.5 µm of
seeded noise — replace it with your own arrays t [s], a [m], or `file="run.csv"`), fits
a0 and τ, and prints E and κ with standard errors and 95 % intervals; the figure shows the
data, the fit and the residuals.
"""

import os
import sys

import matplotlib

if "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import poroslide as ps

# a measurement: 200 points over 60 s at 200 mN on a 25.9 mm sphere
data = ps.synth_indentation(load="200mN", radius="25.9mm", duration="60s", points=200, noise="0.5um", seed=7)
t, a = data.t, data.a

fit = ps.fit_indentation(t, a, load="200mN", radius="25.9mm", thickness="1.5um")
for name in fit.param_names:
    lo, hi = fit.ci95[name]
    print(f"{name:>10} = {fit.params[name]:.5g} ± {fit.stderr[name]:.2g} {fit.units[name]}  (95 %: {lo:.5g} … {hi:.5g})")
print("correlation of the fitted parameters:\n", np.array2string(fit.correlation, precision=3))
print(f"truth: a0 = {data.truth['a0_m']:.5g} m, tau = {data.truth['tau_s']:.5g} s; termination: {fit.termination}")

residual = fit.residuals
fig, (ax, ax_r) = plt.subplots(2, 1, figsize=(6, 5), sharex=True, height_ratios=[3, 1], constrained_layout=True)
ax.plot(t, a * 1e6, ".", ms=3, label="data")
ax.plot(residual["x"], np.asarray(residual["fitted"]) * 1e6, "-", label="fit (P30)")
ax.set(ylabel="contact radius a (µm)", title=f"indentation fit: τ = {fit.params['tau']:.2f} ± {fit.stderr['tau']:.2f} s")
ax.legend()
ax_r.plot(residual["x"], np.asarray(residual["residual"]) * 1e6, ".", ms=3)
ax_r.axhline(0, color="k", lw=0.5)
ax_r.set(xlabel="time t (s)", ylabel="residual (µm)")
out = sys.argv[1] if len(sys.argv) > 1 else "fit_indentation.png"
fig.savefig(out, dpi=150)
print(f"wrote {out}")
