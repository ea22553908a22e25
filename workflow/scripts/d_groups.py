#!/usr/bin/python3
"""Which dimensionless group, if any, fixes region D (docs/study.md, "What sets region D: a
dimensionless account"): prints Markdown tables, nothing fitted.

Per trajectory (a run folder with its summary.csv and resolved pipeline.json) it takes the
materials (mu, sigma, the carrier's density rho, the films' mass thickness h: a segment's mass is
rho h l dz, spec section 4; d_int of the segment contacts) and <d> (from a hold's stress_dimless:
tau <d> / sigma), and forms three times:
  t_cv = mu <d> / sigma             the viscous-capillary time (Ca = gamma_foam t_cv);
  t_in = <d> sqrt(rho h / sigma)     the outlines' inertial-capillary time (a film of mass rho h
                                     per area pulled by its tension over a bubble's size; up to a
                                     constant of the model's tension law);
  t_f  = rho h d_int / mu            the film's inertial-viscous time (its mass against the drag
                                     mu / d_int of the film: the spec's damping rate, inverted).
Their ratios are the materials' own numbers: t_in / t_cv = sqrt(rho h sigma) / mu, and
t_f / t_cv = rho h d_int sigma / (mu^2 <d>), the paper's Laplace number rho sigma <d> / mu^2
with the film's h d_int in place of <d>^2.

  1. per trajectory: the times, and the located end of D (dysmal.analysis.transition, as
     region_d.py) with each candidate at the last hold in D: tau<d>/sigma, Ca = gamma t_cv,
     gamma t_in and gamma t_f (gamma: the foam's shear rate);
  2. the onset of D in the first hold (S's 50-sample mean below 0.9, as region_d.py and
     scripts/d_onset.py) in seconds, in strain, and in units of t_cv, t_in and t_f;
  3. per candidate: the spread of the trajectories' values, within each material (the same
     mu, sigma, rho h and dt) and across materials, as the ratio max / min. A group fixes D where
     its spread across materials is no larger than within them;
  4. for the onset, each unit's prediction (the mean over the trajectories with an onset at the
     same dt and first rate, times the trajectory's unit) set against the trajectories whose
     first hold never fell into D;
  5. the ordered starts (first holds from a relaxed foam, and the holds of a sweep upwards after
     an ordered one, --up): tau<d>/sigma and gamma_w t_in (the wall rate's) of each, whether it
     fell into D, and whether each number separates the holds that fell from those that did not.

A trajectory is NAME=RUN_DIR. Without --trajectory: the top decade's six runs, the region-D
study's three, film_mass's runs that have a first hold, and the trial holds of
docs/figures/d_onset/ (run IV's foam at other dt and film masses).

  d_groups.py [--trajectory IV=workflow/results/top_decade/run_IV ...] [--lowest 29.1]
"""
import argparse
import csv
import gzip
import json
import math
import os
import sys
import zlib

from study_csv import DERIVED, read_csv
from dysmal.analysis import by_order, d_holds, running_onset, transition, _f  # noqa: E402
from dysmal.io import series_path  # noqa: E402

DEFAULT = ([f"{r}=workflow/results/top_decade/run_{r}" for r in ("I", "II", "III", "IV", "V", "VI")]
           + [f"{r}=workflow/results/region_d/run_{r}" for r in ("IV_s3", "V_s2", "V_s3")]
           + [f"film_{r}=workflow/results/film_mass/run_{r}" for r in ("IV_half", "IV_model", "IV_double",
                                                                        "III_half", "III_model", "III_double")]
           + [f"trial_{r}=docs/figures/d_onset/{r}" for r in ("dt10p1", "dt07", "dt05", "half", "half2p1", "half146",
                                                               "dbl", "dblp1", "quad58")])
ONSET_KEY = "d_onset.onset t_end={!r} window=50 level=0.9"  # region_d.py's record of the onset


def materials(run_dir):
    """mu, sigma, rho, h (the mass thickness, default the segment contacts' d_e), d_int and dt
    from the run's resolved pipeline."""
    with open(os.path.join(run_dir, "pipeline.json")) as f:
        p = json.load(f)
    m = p["materials"]
    contact = next((x for x in p.get("forces", []) if x.get("type") == "segment_contact"), {})
    d_e, d_int = float(contact.get("d_e", 1e-5)), float(contact.get("d_int", 2e-5))
    return {"mu": float(m["viscosity"]), "sigma": float(m["surface_tension"]), "rho": float(m.get("density", 1000.0)),
            "h": float(m.get("mass_thickness", d_e)), "d_int": d_int, "dt": float(p["integrator"]["dt"])}


def rows_so_far(path):
    """A series' rows, also of a run still writing it: a compressed series then ends in the middle
    of its stream, and what decodes, to its last whole line, is read."""
    try:
        return read_csv(path)
    except EOFError:
        with open(series_path(path), "rb") as f:
            text = zlib.decompressobj(wbits=31).decompress(f.read()).decode()
        lines = text[:text.rfind("\n") + 1].splitlines()
        return list(csv.DictReader(line for line in lines if not line.startswith("#")))


def onset(run_dir, t_end):
    """The first hold's onset of D from the run's deformation series where it is here, else from
    region_d.py's record in derived.json.gz (read only: this script writes nothing); the string
    'not kept' where neither is."""
    path = series_path(os.path.join(run_dir, "deformation.csv"))
    if path:
        s = [(float(x["time"]), float(x["nematic_order"])) for x in rows_so_far(os.path.join(run_dir, "deformation.csv"))
             if 0.02 <= float(x["time"]) <= t_end]
        return running_onset(s)
    cache = os.path.join(run_dir, DERIVED)
    if os.path.exists(cache):
        with gzip.open(cache, "rt") as f:
            got = json.load(f)
        if ONSET_KEY.format(t_end) in got:
            return got[ONSET_KEY.format(t_end)]
    return "not kept"


def times(mat, d):
    return {"t_cv": mat["mu"] * d / mat["sigma"], "t_in": d * math.sqrt(mat["rho"] * mat["h"] / mat["sigma"]),
            "t_f": mat["rho"] * mat["h"] * mat["d_int"] / mat["mu"]}


def same(x, y):
    return math.isclose(x, y, rel_tol=1e-9)


def ordered_starts(runs, up_dir):
    """Section 5: every hold that starts from ordered flow (a first hold from a relaxed foam, and
    each hold of a sweep upwards after an ordered one), with its tau<d>/sigma over the hold and
    gamma_w t_in (gamma_w the wall rate: the protocol's, so that the number does not depend on
    what the hold did), and whether it fell into D (a first hold: its onset; a hold of the sweep
    up: its mean S below 0.9). For each number, the largest among the holds that stayed ordered
    against the smallest among those that fell: a number that sets where the ordered flow gives
    way separates them."""
    print("\n### 5. Ordered starts: which number separates the holds that fell into D from those that did not\n")
    rows = []  # (name, material, rate, tau<d>/sigma, gamma t_in, fell)
    for r in runs:
        if "first" in r:
            first = r["rows"][0]
            fell = "onset" in r
            if fell or r["never"]:
                rows.append((r["name"], r["material"], r["first"][0], _f(first, "stress_dimless"),
                             r["first"][0] * r["t_in"], "fell" if fell else "stayed ordered"))
    if up_dir and os.path.exists(os.path.join(up_dir, "summary.csv")):
        mat = materials(up_dir)
        holds = read_csv(os.path.join(up_dir, "summary.csv"))
        d = _f(holds[0], "stress_dimless") * mat["sigma"] / _f(holds[0], "shear_stress")
        t_in = times(mat, d)["t_in"]
        label = next((r["material"] for r in runs if material_key(r["mat"]) == material_key(mat)), "?")
        for prev, h in zip(holds, holds[1:]):
            if _f(h, "wall_shear_rate") <= _f(prev, "wall_shear_rate") or _f(prev, "nematic_order") < 0.9:
                continue  # not a step up from ordered flow
            rows.append((f"{up_dir.rstrip('/').split('/')[-2]}/{os.path.basename(up_dir.rstrip('/'))} up", label,
                         _f(h, "wall_shear_rate"), _f(h, "stress_dimless"), _f(h, "wall_shear_rate") * t_in,
                         "fell" if _f(h, "nematic_order") < 0.9 else "stayed ordered"))
    print("(gamma_w: the hold's wall rate. tau<d>/sigma is the hold's mean, in a hold that fell mostly region D's. A "
          "hold of the sweep up counts as fallen when its mean S is below 0.9.)\n")
    print("| hold | material | wall rate (1/s) | tau<d>/sigma | gamma_w t_in | outcome |")
    print("|---|---|---|---|---|---|")
    for name, label, rate, tau, g, out in sorted(rows, key=lambda x: x[4]):
        print(f"| {name} | {label} | {rate:.4g} | {tau:.3f} | {g:.3f} | {out} |")
    print()
    for k, what in ((3, "tau<d>/sigma"), (4, "gamma_w t_in")):
        kept = [x[k] for x in rows if x[5] != "fell"]
        fell = [x[k] for x in rows if x[5] == "fell"]
        if kept and fell:
            verdict = "separates them" if max(kept) < min(fell) else "does not separate them"
            print(f"- {what}: the largest that stayed ordered {max(kept):.3f}, the smallest that fell {min(fell):.3f}: "
                  f"{verdict}.")
    kept = [x for x in rows if x[5] != "fell"]
    fell = [x for x in rows if x[5] == "fell"]
    if kept and fell:
        # The rule "it falls where both numbers reach a threshold": with the thresholds at the
        # fallen holds' smallest values, it holds when no hold that stayed ordered reaches both.
        t_min, g_min = min(x[3] for x in fell), min(x[4] for x in fell)
        against = [x for x in kept if x[3] >= t_min and x[4] >= g_min]
        if against:
            print(f"- both together (fell where tau<d>/sigma >= {t_min:.3f} and gamma_w t_in >= {g_min:.3f}): "
                  f"contradicted by {', '.join(x[0] for x in against)}.")
        else:
            t_lo = max([x[3] for x in kept if x[4] >= g_min], default=float("nan"))
            g_lo = max([x[4] for x in kept if x[3] >= t_min], default=float("nan"))
            print(f"- both together: every hold that fell has tau<d>/sigma >= {t_min:.3f} and gamma_w t_in >= "
                  f"{g_min:.3f}, and none that stayed ordered has both; the thresholds lie in ({t_lo:.3f}, {t_min:.3f}] "
                  f"and ({g_lo:.3f}, {g_min:.3f}] (nan: no hold bounds it from below).")


def spread(values):
    v = [x for x in values if isinstance(x, float) and x > 0]
    return max(v) / min(v) if len(v) >= 2 else None


def material_key(mat):
    """A material and its time step: the trial holds show the onset moving with dt at one
    material (docs/study.md), so trajectories at another dt are not counted as replicates."""
    return (mat["mu"], mat["sigma"], mat["rho"] * mat["h"], mat["dt"])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--trajectory", action="append", default=None, metavar="NAME=RUN_DIR")
    ap.add_argument("--lowest", type=float, default=29.13788260551113,
                    help="the slowest hold used to locate D's end, 1/s (default: the region-D study's last rate)")
    ap.add_argument("--rate", type=float, default=116.0,
                    help="the first holds' rate whose onsets section 3 compares (default 116 1/s)")
    ap.add_argument("--up", default="workflow/results/hysteresis/run_IV",
                    help="a run swept upwards whose holds after an ordered one count as ordered starts (section 5); "
                    "'' for none")
    ap.add_argument("--dt", type=float, default=1e-6,
                    help="the time step whose trajectories the spreads compare (default the seed's, 1 us)")
    a = ap.parse_args()
    given = a.trajectory is not None
    runs = []
    for spec in a.trajectory or DEFAULT:
        name, sep, run_dir = spec.partition("=")
        if not sep:
            sys.exit(f"error: --trajectory {spec!r}: expected NAME=RUN_DIR")
        summary = os.path.join(run_dir, "summary.csv")
        if not os.path.exists(summary) or not os.path.exists(os.path.join(run_dir, "pipeline.json")):
            if given:
                sys.exit(f"error: --trajectory {spec!r}: {run_dir} has no summary.csv and pipeline.json")
            continue  # a default run not started yet
        rows = [r for r in read_csv(summary) if _f(r, "wall_shear_rate") >= a.lowest * (1 - 1e-9)]
        if not rows:
            continue
        mat = materials(run_dir)
        d = _f(rows[0], "stress_dimless") * mat["sigma"] / _f(rows[0], "shear_stress")
        runs.append({"name": name, "dir": run_dir, "rows": rows, "mat": mat, "d": d, **times(mat, d)})
    if not runs:
        sys.exit("error: no trajectory has a summary yet")
    keys = {}
    for r in runs:
        keys.setdefault(material_key(r["mat"]), f"M{len(keys) + 1}")
        r["material"] = keys[material_key(r["mat"])]

    print("## Region D: a dimensionless account\n")
    print("### The materials\n")
    print("(A material here is mu, sigma, rho h and the time step dt.)\n")
    print("| material | mu (Pa s) | sigma (N/m) | rho h (kg/m^2) | dt (us) | t_in / t_cv = sqrt(rho h sigma) / mu | "
          "t_f / t_cv | trajectories |")
    print("|---|---|---|---|---|---|---|---|")
    for key, label in keys.items():
        mine = [r for r in runs if r["material"] == label]
        r0 = mine[0]
        print(f"| {label} | {key[0]:.4g} | {key[1]:.4g} | {key[2]:.3g} | {key[3] * 1e6:.3g} | {r0['t_in'] / r0['t_cv']:.3f} | "
              f"{r0['t_f'] / r0['t_cv']:.4f} | {', '.join(r['name'] for r in mine)} |")

    print(f"\n### 1. The end of D per trajectory (holds from the top rate down to {a.lowest:.4g} 1/s), at its last "
          "hold in D\n")
    print("| trajectory | material | dt (us) | <d> (mm) | t_cv (ms) | t_in (ms) | t_f (ms) | holds | last in D: wall "
          "rate (1/s) | tau<d>/sigma | Ca = gamma t_cv | gamma t_in | gamma t_f |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in runs:
        head = (f"| {r['name']} | {r['material']} | {r['mat']['dt'] * 1e6:.3g} | {r['d'] * 1e3:.4f} | "
                f"{r['t_cv'] * 1e3:.4f} | {r['t_in'] * 1e3:.4f} | {r['t_f'] * 1e3:.4f} | {len(r['rows'])} |")
        holds = d_holds(r["rows"], 0.0)
        t = transition(holds) if len(holds) >= 3 else None
        if t is None:
            why = "fewer than 3 holds" if len(holds) < 3 else "none located"
            print(f"{head} {why} | | | | |")
            continue
        o = by_order(holds)
        last = next(x for x in holds if abs(_f(x, "wall_shear_rate") - o["wall_rate_above"]) <= 1e-9 * o["wall_rate_above"])
        g = _f(last, "foam_shear_rate")
        r["end"] = {"tau<d>/sigma": _f(last, "stress_dimless"), "Ca": _f(last, "capillary_number"),
                    "gamma t_in": g * r["t_in"], "gamma t_f": g * r["t_f"]}
        e = r["end"]
        print(f"{head} {o['wall_rate_above']:.4g} | {e['tau<d>/sigma']:.3f} | {e['Ca']:.4f} | {e['gamma t_in']:.3f} | "
              f"{e['gamma t_f']:.4f} |")

    print("\n### 2. The onset of D in the first hold\n")
    print("(The hold's own tau<d>/sigma and gamma t_in, gamma its foam rate, say where it lies against D's end.)\n")
    print("| trajectory | material | dt (us) | first hold: wall rate (1/s), length (s) | its tau<d>/sigma | its gamma t_in "
          "| onset (s) | strain | / t_cv | / t_in | / t_f |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in runs:
        first = r["rows"][0]
        end, rate = _f(first, "hold_end_time"), _f(first, "wall_shear_rate")
        on = onset(r["dir"], end)
        r["first"], r["never"] = (rate, end), on is None
        if isinstance(on, float):
            r["onset"] = {"s": on, "strain": on * rate, "/ t_cv": on / r["t_cv"], "/ t_in": on / r["t_in"],
                          "/ t_f": on / r["t_f"]}
            x = r["onset"]
            cells = f"{on:.3f} | {x['strain']:.1f} | {x['/ t_cv']:.0f} | {x['/ t_in']:.0f} | {x['/ t_f']:.0f}"
        else:
            cells = (f"none in {end:g} s" if on is None else on) + " | | | |"
        print(f"| {r['name']} | {r['material']} | {r['mat']['dt'] * 1e6:.3g} | {rate:.4g}, {end:g} | "
              f"{_f(first, 'stress_dimless'):.3f} | {_f(first, 'foam_shear_rate') * r['t_in']:.3f} | {cells} |")

    print("\n### 3. Which group is fixed: each candidate's spread (max / min) within and across materials\n")
    base_dt = a.dt
    print(f"(At dt = {base_dt * 1e6:g} us only, and for the onset first holds at {a.rate:g} 1/s only. Within: the largest spread among one material's trajectories. "
          "Across: the spread of the materials' means. A group that fixes D spreads across materials no more "
          "than within them.)\n")
    print("| quantity | candidate | within a material | across materials | materials with a value |")
    print("|---|---|---|---|---|")
    for what, field, names in (("end of D", "end", ("tau<d>/sigma", "Ca", "gamma t_in", "gamma t_f")),
                               ("onset, same rate only", "onset", ("s", "strain", "/ t_cv", "/ t_in", "/ t_f"))):
        for c in names:
            by_mat = {}
            for r in runs:
                if field in r and same(r["mat"]["dt"], base_dt) and (field == "end" or same(r["first"][0], a.rate)):
                    by_mat.setdefault(r["material"], []).append(r[field][c])
            within = [s for s in (spread(v) for v in by_mat.values()) if s is not None]
            means = [sum(v) / len(v) for v in by_mat.values()]
            across = spread(means)
            print(f"| {what} | {c} | {max(within):.2f} |" if within else f"| {what} | {c} | - |", end="")
            print(f" {across:.2f} | {len(means)} |" if across else f" - | {len(means)} |")

    print("\n### 4. The onset each unit predicts where the first hold never fell into D\n")
    timed = [r for r in runs if "onset" in r]
    never = [r for r in runs if "onset" not in r and r.get("first") and r["never"]]
    if not timed or not never:
        print("(needs trajectories with an onset and without one)")
    else:
        onset_predictions(timed, never)
    ordered_starts(runs, a.up)


def onset_predictions(timed, never):
    units = {"s": lambda r: 1.0, "strain": lambda r: 1.0 / r["first"][0], "/ t_cv": lambda r: r["t_cv"],
             "/ t_in": lambda r: r["t_in"], "/ t_f": lambda r: r["t_f"]}
    print("(Each unit's mean onset over the trajectories with one at the same dt and first rate, times the trajectory's unit; "
          "a prediction inside the hold that never fell into D speaks against the unit.)\n")
    print("| trajectory | material | dt (us) | hold (s) | from | " + " | ".join(f"predicted, {c}" for c in units)
          + " |")
    print("|---|---|---|---|---|" + "---|" * len(units))
    for r in never:
        basis = [x for x in timed if same(x["mat"]["dt"], r["mat"]["dt"]) and same(x["first"][0], r["first"][0])]
        if not basis:
            print(f"| {r['name']} | {r['material']} | {r['mat']['dt'] * 1e6:.3g} | {r['first'][1]:g} | no trajectory "
                  "with an onset at this dt and rate |" + " |" * len(units))
            continue
        mean = {c: sum(x["onset"][c] for x in basis) / len(basis) for c in units}
        cells = [", ".join(x["name"] for x in basis)]
        for c, unit in units.items():
            p = mean[c] * unit(r)
            cells.append(f"{p:.3f} s" + (" (inside)" if p < r["first"][1] else ""))
        print(f"| {r['name']} | {r['material']} | {r['mat']['dt'] * 1e6:.3g} | {r['first'][1]:g} | "
              + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
