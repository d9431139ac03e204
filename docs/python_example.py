"""rockfrag from Python: a scenario's motions, a bridge population, rocking against
the as-built column, and a fragility curve.

    pip install ./crates/python matplotlib
    python docs/python_example.py [OUT_DIR]

writes OUT_DIR/python_example.png (default: the current directory).
"""
import pathlib
import sys

import matplotlib.pyplot as plt
import numpy as np

import rockfrag

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")

# 1. Twenty far-field motions of an M 7.0 strike-slip event at R_rup = 15 km on rock
#    (Rezaeian and Der Kiureghian 2010), with every IM of the study in `table`.
records, table = rockfrag.synth("far-field", 7.0, 15.0, 760.0, n=20, seed=42)
print(f"{len(records)} motions, median PGV {table['pgv_m_s'].median():.3f} m/s")

# 2. Twenty pre-1971 California single-column bridges (Latin hypercube, Table 1).
bridges = rockfrag.sample_population(n=20, seed=7)

# 3. Each bridge under one motion scaled by 3, on its rocking footing and as built.
rows = []
for (_, b), rec in zip(bridges.iterrows(), records):
    rock = rockfrag.simulate_rocking(rec, omega_n=b.omega_n_rad_s, zeta=b.zeta, he=b.he_m, b=b.b_m, scale=3.0)
    fixed = rockfrag.simulate_fixed_base(rec, omega_n=b.omega_n_rad_s, zeta=b.zeta, he=b.he_m, uy=b.uy_m,
                                         post_yield=b.post_yield_ratio, hysteresis="degrading", scale=3.0)
    rows.append((b.alpha_rad, rock["class"], rock["drift_ratio"], fixed["drift_ratio"], fixed["ductility"]))
classes = [r[1] for r in rows]
print("rocking classes:", {c: classes.count(c) for c in ("full_contact", "rocking", "overturning")})
print(f"median column drift: rocking {np.median([r[2] for r in rows]):.4f}, "
      f"as built {np.median([r[3] for r in rows]):.4f}")

# 4. Fragility of the Fig. 21 bridge for three slenderness values (the paper's models).
fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
for alpha in (np.pi / 20, np.pi / 15, np.pi / 10):
    curves = rockfrag.fragility(alpha=alpha)
    ax1.semilogx(curves["pgv_m_s"], curves["p_overturn"], label=f"overturning, alpha = pi/{np.pi / alpha:.0f}")
ax1.semilogx(curves["pgv_m_s"], curves["asbuilt_ds4"], "k--", label="as built, DS4")
ax1.set_xlabel("PGV (m/s)")
ax1.set_ylabel("Probability")
ax1.set_title("Fig. 21 bridge, paper's models")
ax1.legend(fontsize=8)
colours = {"full_contact": "tab:green", "rocking": "tab:blue", "overturning": "tab:red"}
for cls, colour in colours.items():
    pts = [(r[3], r[2]) for r in rows if r[1] == cls]
    if pts:
        ax2.scatter(*zip(*pts), c=colour, label=cls.replace("_", " "))
lim = [1e-4, 1e-1]
ax2.plot(lim, lim, "k:", lw=0.8, label="equal drift")
ax2.set_xscale("log")
ax2.set_yscale("log")
ax2.set_xlim(lim)
ax2.set_ylim(lim)
ax2.set_xlabel("As-built column drift ratio")
ax2.set_ylabel("Rocking-bridge column drift ratio")
ax2.set_title("20 bridges, one motion each (x 3)")
ax2.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "python_example.png", dpi=120)
print(f"written {out / 'python_example.png'}")
