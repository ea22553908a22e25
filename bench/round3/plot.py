#!/usr/bin/python3
"""docs/figures/pareto_round3.png from docs/figures/round3_holds.csv: run V at 116 1/s, stress against
seed for each variant (error bars: the difference's block standard error; seed's own for seed) over
the speed from paired processes (docs/performance.md, "Round 3, second piece").
  /usr/bin/python3 bench/round3/plot.py   (from the repository root)"""
import csv, matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
rows=[r for r in csv.DictReader(l for l in open("docs/figures/round3_holds.csv") if not l.startswith("#"))]
# speed relative to seed from the paired processes (docs/performance.md): seed 1, fast 1.7, every2 1.09
speed={"seed (the top-decade study's run V)":1.0,"fast (k_e 1e4, dt 2 us)":1.7,"redistribution every 2 steps, max_step 1e-5 m":1.09}
seed=[r for r in rows if r["variant"].startswith("seed")][0]
s0=float(seed["stress_Pa"]); e0=float(seed["stress_block_se_Pa"])
fig,ax=plt.subplots(figsize=(6,4))
for r in rows:
    if r["run"]!="V": continue
    s=float(r["stress_Pa"]); e=float(r["stress_block_se_Pa"])
    d=100*(s/s0-1); err=100*((e/s0)**2+(0 if r is seed else (e0/s0)**2))**0.5
    ax.errorbar(speed[r["variant"]], d, yerr=err, fmt="o", capsize=3)
    ax.annotate(r["variant"].split(" (")[0], (speed[r["variant"]], d), textcoords="offset points", xytext=(6,6), fontsize=8)
ax.axhline(0,color="0.6",lw=0.8)
ax.axhspan(-0.4,0.4,color="0.9",zorder=0)
ax.set_xlabel("simulated time per wall hour, over seed's (paired processes)")
ax.set_ylabel("wall stress against seed (%)")
ax.set_title("Run V, 2 s at 116 1/s, 240 bubbles: speed against error\n(band: runs III and IV, two foams, 0.4 % apart)",fontsize=9)
fig.tight_layout(); fig.savefig("docs/figures/pareto_round3.png",dpi=130)
