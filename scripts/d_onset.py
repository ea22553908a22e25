#!/usr/bin/python3
"""When a sheared foam falls into region D (docs/study.md, "What sets the transition"): for each
run folder, the first time at which the 50-ms running mean of the nematic order S (deformation.csv)
falls below 0.9, within the first hold, and the first hold's stress, tau<d>/sigma, S, layering
contrast (std/mean of layering.csv's bin fractions) and the velocity profile's alternation index
(workflow/scripts/flow_curve.py). Prints one markdown row per folder.

  d_onset.py NAME=RUN_DIR [NAME=RUN_DIR ...]
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "workflow", "scripts"))
from flow_curve import alternation  # noqa: E402
from study_csv import derived, read_csv  # noqa: E402
from dysmal.analysis import layering_contrast  # noqa: E402  (study_csv puts python/ on the path)


def onset(run_dir, t_end, window=50, level=0.9):
    """The first time in (0.02 s, t_end] where the mean of S over the next `window` samples falls
    below `level`; None if it never does."""
    def compute():
        s = [(float(x["time"]), float(x["nematic_order"])) for x in read_csv(os.path.join(run_dir, "deformation.csv"))
             if 0.02 <= float(x["time"]) <= t_end]
        for i in range(len(s) - window + 1):
            if sum(v for _, v in s[i:i + window]) / window < level:
                return s[i][0]
        return None
    return derived(run_dir, f"d_onset.onset t_end={t_end!r} window={window!r} level={level!r}",
                   ["deformation.csv"], compute)


def main():
    print("| run | onset of D | tau (Pa) | tau<d>/sigma | S | layering contrast | alternation |")
    print("|---|---|---|---|---|---|---|")
    for arg in sys.argv[1:]:
        name, d = arg.split("=", 1)
        first = read_csv(os.path.join(d, "summary.csv"))[0]
        rate, end = float(first["wall_shear_rate"]), float(first["hold_end_time"])
        on = onset(d, end)
        prof = sorted((float(r["y"]), float(r["vx_mean"])) for r in read_csv(os.path.join(d, "velocity_profile.csv"))
                      if abs(float(r["wall_shear_rate"]) - rate) < 1e-6)
        fr = [float(r["fraction"]) for r in read_csv(os.path.join(d, "layering.csv"))
              if abs(float(r["wall_shear_rate"]) - rate) < 1e-6]
        alt = alternation([v for _, v in prof])
        print(f"| {name} | {f'{on:.2f} s' if on is not None else f'none in {end:g} s'} | "
              f"{float(first['shear_stress']):.2f} | {float(first['stress_dimless']):.3f} | "
              f"{float(first['nematic_order']):.2f} | {layering_contrast(fr):.2f} | "
              f"{alt:.2f} |")


if __name__ == "__main__":
    main()
