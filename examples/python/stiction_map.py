"""Draw a stiction map (MODEL.md §8): for each sliding velocity, the static time above
which sliding starts with a friction peak, on the paper's PDMA film at 200 mN.

    python examples/python/stiction_map.py [output.png]

A contact that grew beyond its steady sliding size a_s during the hold relaxes down
when sliding starts, and friction (∝ a^{9/2}) overshoots: a peak iff
t_sta > t_c = τ [artanh(ā_s²) − ā_s²]. Below Pe0 = 1 the steady contact is the static
one and there is no peak whatever the hold. The colour shows the predicted peak height
(a/a_s)^{9/2} after each hold.
"""

import os
import sys

import matplotlib
import matplotlib.ticker

if "MPLBACKEND" not in os.environ:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import poroslide as ps

contact = ps.Contact(ps.Film.pdma(), radius="25.9mm", load="200mN")
pe0 = np.linspace(0.5, 12, 47)
boundary = ps.stiction_map(pe0, contact=contact)
t_c = np.asarray(boundary.critical_static_time_s, dtype=float)  # NaN where no peak is possible
v_um = boundary.velocity_m_per_s * 1e6

holds = np.geomspace(0.3, 300, 31)  # s
height = np.full((holds.size, pe0.size), np.nan)
for i, t_sta in enumerate(holds):
    m = ps.stiction_map(pe0, static_time=t_sta, contact=contact)
    ratio = np.array([np.nan if r is None else r for r in m.peak_over_steady], dtype=float)
    height[i] = np.where(np.asarray(m.peak, dtype=bool), ratio, 1.0)

fig, ax = plt.subplots(figsize=(6.5, 4.5), constrained_layout=True)
mesh = ax.pcolormesh(v_um, holds, height, shading="nearest", cmap="magma_r", vmin=1.0)
fig.colorbar(mesh, label="predicted peak $F_{peak}/F_s = (a/a_s)^{9/2}$")
ax.plot(v_um, t_c, "c-", lw=2, label="critical static time $t_c$")
ax.set(xscale="log", yscale="log", xlabel="sliding velocity v (µm/s)", ylabel="static time $t_{sta}$ (s)")
ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
ax.set_xticks([3, 5, 10, 20, 50])
ax.set_title(f"stiction map, PDMA film, F = 200 mN ($a_0$ = {contact.a0 * 1e6:.0f} µm, τ = {contact.tau:.0f} s)")
ax.legend(loc="upper right")
out = sys.argv[1] if len(sys.argv) > 1 else "stiction_map.png"
fig.savefig(out, dpi=150)
first = int(np.argmax(np.isfinite(t_c)))
print(f"wrote {out}: peaks possible from v = {v_um[first]:.1f} µm/s (Pe0 = {pe0[first]:.2f}), t_c = {t_c[first]:.3g} s there")
