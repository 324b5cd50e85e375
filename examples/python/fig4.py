"""The paper's Fig. 4 with matplotlib: contact radius and friction against sliding
time at v = 45 µm/s after ten static times, numerical model (solid) and the
approximate law P34 (dashed), on the paper's PDMA film (MODEL.md §6–§8).

    python examples/python/fig4.py [output.png]

Without an argument the figure is written to fig4.png in the current directory
(set MPLBACKEND to show it in a window instead; in a notebook, call plt.show()).
"""

import sys

import matplotlib

if "MPLBACKEND" not in __import__("os").environ:
    matplotlib.use("Agg")
import matplotlib.pyplot as plt

import poroslide as ps

contact = ps.Contact(ps.Film.pdma(), radius="25.9mm", load="200mN")
velocity = "45um/s"
static_times = [0.8, 1.8, 3.0, 4.0, 4.7, 6.9, 12.1, 16.9, 29.9, 51.9]  # s, as in the paper

fig, (ax_a, ax_f) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
colours = plt.cm.viridis([i / (len(static_times) - 1) for i in range(len(static_times))])
for t_sta, colour in zip(static_times, colours):
    numerical = ps.slide(contact, velocity=velocity, static_time=t_sta, duration="40s", points=161)
    p34 = ps.slide(contact, velocity=velocity, static_time=t_sta, duration="40s", points=161, model="approx")
    a_s = numerical.summary["steady_radius_m"]
    ax_a.plot(numerical.t_sli, numerical.a / a_s, color=colour, label=f"$t_{{sta}}$ = {t_sta} s")
    ax_a.plot(p34.t_sli, p34.a / a_s, color=colour, ls="--", lw=1)
    ax_f.plot(numerical.t_sli, numerical.ft * 1e3, color=colour)
    ax_f.plot(p34.t_sli, p34.ft * 1e3, color=colour, ls="--", lw=1)

pe0 = contact.peclet(velocity)
ax_a.set(xlabel="sliding time $t_{sli}$ (s)", ylabel="$a / a_s$", title=f"(a) contact radius, Pe$_0$ = {pe0:.2f}")
ax_f.set(xlabel="sliding time $t_{sli}$ (s)", ylabel="$F_t$ (mN)", title="(b) friction (scaling law, prefactor unknown)")
ax_a.legend(fontsize=7, ncol=2, loc="lower right")
(solid,) = ax_f.plot([], [], "k-")
(dashed,) = ax_f.plot([], [], "k--", lw=1)
ax_f.legend([solid, dashed], ["numerical model (§7)", "approximate law P34 (§6)"], fontsize=8)

out = sys.argv[1] if len(sys.argv) > 1 else "fig4.png"
fig.savefig(out, dpi=150)
print(f"wrote {out}: a_s = {a_s * 1e6:.1f} µm, Pe0 = {pe0:.3f}")
