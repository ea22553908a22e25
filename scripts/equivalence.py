#!/usr/bin/python3
"""The equivalence protocol (docs/performance.md, "Round 4"): is a build or a setting the same
physics as the seed's, judged by the spread between trajectories rather than by bits?

Two trajectories of one foam's physics: the top-decade study's runs III and IV (the same
materials and protocol, foams of seeds 1 and 2), each from its relaxed state (kept, or relaxed
anew with the study's own relax pipeline, which gives the same state), swept over
116 (2 s), 92.1 (2 s), 36.7 (1 s) and 11.6 1/s (1 s) by default. 116 and 92.1 1/s are the study's
first two holds, so the `seed` variant's first two rows must equal the study's summary digit for
digit (checked, when the study's summary is there), and run IV's transition out of region D lies
between them (S rises by 0.064 from 116 to 92.1 1/s in the study).

Each variant (VARIANTS below: its --set overrides) runs both trajectories. For each rate and
quantity (wall stress, foam shear rate, S, a/b - 1, layering contrast) the table gives the
variant's mean over the two trajectories against the seed's, and the bound: the larger of the two
trajectory spreads |III - IV| (the seed's and the variant's own), or, where it is larger, twice
the standard error of the difference of the two means ("2 SE": each run's window mean has its
error from 8 blocks of its series, recorded in the run's derived.json.gz while the series are
there): a spread far below the windows' own noise (two trajectories doing the same thing, as a
plug sliding on its wall films) cannot tell a variant apart, and would fail any change. A
variant passes where |mean difference| <= bound, and where run IV still shows the transition (S
rises by more than flow_curve.MIN_RISE from 116 to 92.1 1/s). With two trajectories this detects
a shift as large as the trajectories' own difference, not a smaller one; docs/performance.md
says what that is.

  equivalence.py --out DIR [--protocol top|low] [--variant seed --variant fast ...] [--jobs 2]
                 [--shear build/shear] [--holds 2,2,1,1] [--table-only]

--protocol low goes on below the top decade: from the top-decade study's final states (the end of
its 1.16 1/s hold) over 3.67 (1 s) and 1.16 1/s (2 s), the paper's hold at the lowest rate; no
transition is checked there, and the seed's rows have no study summary to equal. --protocol
poly_low is the same on the polydisperse study's two lognormal 0.35 foams (seeds 1 and 2), from
their final states (the end of their 2.5 1/s hold) over 1.16 and 0.5 1/s (2 s each), the rates
of workflow/config/polydisperse_low.yaml, with the swirl correlation length as a sixth quantity.
A protocol needs its own DIR.

Each run is DIR/run_VARIANT_RUN (its log DIR/logs/sweep_VARIANT_RUN.log), a study folder that
workflow/scripts/finish_runs.py can bring under the results policy once every run has finished.
Runs are resumable: a finished run (its final_state.json, or listed in DIR/manifest.json) is kept, a stopped one resumed from its
checkpoint; SIGTERM or SIGINT stops every run at a checkpoint (exit 75). Writes DIR/table.csv
and DIR/table.md and prints the table; exits 1 where a variant fails, 0 otherwise (a variant not
yet run is listed as such). Compute: the seed variant is 6 s of simulated time per trajectory,
about 35 min of one core at 2900 steps/s.
"""
import argparse
import csv
import json
import os
import signal
import statistics
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "workflow", "scripts"))
from flow_curve import MIN_RISE  # noqa: E402
from study_csv import open_text, read_csv, series_path  # noqa: E402
from dysmal.analysis import block_standard_error, layering_contrast  # noqa: E402  (study_csv puts python/ on the path)
from study_csv import MissingSeries, derived  # noqa: E402

TOP = os.path.join(ROOT, "workflow", "results", "top_decade")
STUDY = TOP
RUNS = ["III", "IV"]
# The protocols: "top" sweeps the top decade from each run's relaxed state; "low" goes on below
# it, from the top-decade study's final states (the end of its 1.16 1/s hold), over 3.67 1/s
# (1 s) and 1.16 1/s (2 s): the rate the lower-decade study ends at, with the paper's 2-s hold.
# "poly_low" is the low protocol on the polydisperse study's lognormal 0.35 foams (seeds 1 and
# 2), from their final states (the end of their 2.5 1/s hold), over the rates of
# workflow/config/polydisperse_low.yaml, 1.16 and 0.5 1/s, 2 s each, with the swirl
# correlation length among the quantities: may that study run at a faster preset?
PROTOCOLS = {
    "top": {"rates": [116.0, 92.14207522801665, 36.682420857953204, 11.6], "holds": "2,2,1,1",
            "start": "relaxed", "study": TOP, "runs": ["III", "IV"]},
    "low": {"rates": [3.6682420857953204, 1.16], "holds": "1,2", "start": "final", "study": TOP,
            "runs": ["III", "IV"]},
    "poly_low": {"rates": [1.16, 0.5], "holds": "2,2", "start": "final",
                 "study": os.path.join(ROOT, "workflow", "results", "polydisperse"),
                 "runs": ["lognormal_035", "lognormal_035_s2"], "swirl": True},
}
RATES = PROTOCOLS["top"]["rates"]  # the study's own rates, to the digit (set by --protocol)
START = "relaxed"
PAIRED = False  # every variant from the seed's own states (the low protocol): set with --protocol
# In a paired protocol a trajectory does not leave itself (the seed with a 1-ppm longer step,
# `jitter`, gives the same window means to 1e-6 over the low protocol), so a plug sliding at a
# steady stress has a window error of 0.01 % and any change of the wall films shows. A variant may
# move one trajectory by RESOLUTION of the seed's value: a tenth of the smallest stress change per
# rate step of the seed's flow curves at 14.6 -> 11.6 1/s (5.9-9.7 %, the top decade's
# study_summary.csv), rounded down, so that no variant moves a located feature by a rate step.
RESOLUTION = 0.005
VARIANTS = {
    "seed": [],
    "fast": ["forces.2.k_e=1e4", "forces.3.k_e=1e4", "integrator.dt=2e-6"],
    "every2": ["post_step.0.every=2", "post_step.0.max_step=1e-5"],
    "soft8": ["forces.2.k_e=1e3", "forces.3.k_e=1e3", "integrator.dt=8e-6"],
    # for the lower decade, where the surface moves slowly: redistribution every 4 steps (the
    # same largest node speed, 5 m/s), alone and with fast; the budget measured every 100 steps
    # (a multiple of 4)
    "every4": ["post_step.0.every=4", "post_step.0.max_step=2e-5", "budget.every=100"],
    "fast_every4": ["forces.2.k_e=1e4", "forces.3.k_e=1e4", "integrator.dt=2e-6", "post_step.0.every=4",
                    "post_step.0.max_step=4e-5", "budget.every=100"],
    # soft8 with redistribution every 4 steps (its largest node speed kept, 0.625 m/s), the
    # budget measured every 100 steps: at 1.16 1/s redistribution is 29 % of a soft8 step
    "soft8_every4": ["forces.2.k_e=1e3", "forces.3.k_e=1e3", "integrator.dt=8e-6", "post_step.0.every=4",
                     "post_step.0.max_step=2e-5", "budget.every=100"],
    # the seed's physics with its bits perturbed: a time step 1 ppm longer. It measures how far
    # one trajectory goes from itself over the protocol when only its round-off changes, the
    # bound a paired protocol (every variant from the same state) has to hold a variant to
    "jitter": ["integrator.dt=1.000001e-6"],
    # the softest films at half soft8's step, the redistribution's largest node speed kept at 5 m/s
    "soft4": ["forces.2.k_e=1e3", "forces.3.k_e=1e3", "integrator.dt=4e-6", "post_step.0.max_step=2e-5"],
}
QUANTITIES = [("shear_stress", "stress"), ("foam_shear_rate", "foam rate"), ("nematic_order", "S"),
              ("deformation", "a/b - 1"), ("layering_contrast", "contrast")]
SWIRL = ("swirl_length", "swirl length")  # a protocol's with "swirl" (the summary's column)


CHILDREN = []  # the running shear processes, which a SIGTERM or SIGINT is passed on to
STOPPING = []


def on_signal(signum, frame):
    STOPPING.append(signum)
    for p in CHILDREN:
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)


def say(msg):
    print(f"equivalence.py: {msg}", file=sys.stderr, flush=True)


def prepare(out, shear, threads, holds):
    """The starting states and each variant's pipeline files (resolved by shear --check)."""
    os.makedirs(os.path.join(out, "pipelines"), exist_ok=True)
    os.makedirs(os.path.join(out, "logs"), exist_ok=True)
    for run in RUNS if START == "relaxed" else []:
        state = os.path.join(out, f"relax_{run}", "relaxed_state.json")
        if os.path.exists(state):
            continue
        kept = series_path(os.path.join(STUDY, f"relax_{run}", "relaxed_state.json"))  # plain or .gz
        os.makedirs(os.path.dirname(state), exist_ok=True)
        if kept:
            with open_text(kept) as f, open(state, "w") as g:
                g.write(f.read())
            say(f"run {run}: the study's relaxed state")
            continue
        relax = os.path.join(STUDY, "pipelines", f"run_{run}_relax.json")
        say(f"run {run}: relaxing with {os.path.relpath(relax, ROOT)}")
        with open(os.path.join(out, "logs", f"relax_{run}.log"), "w") as log:
            p = subprocess.Popen([shear, "--config", relax, "--out", os.path.dirname(state), "--overwrite",
                                  "--relax-only", "--threads", str(threads)], stdout=log, stderr=subprocess.STDOUT)
            CHILDREN.append(p)
            rc = p.wait()
            CHILDREN.remove(p)
        if STOPPING:
            say(f"stopped during run {run}'s relaxation (it starts over on the next call)")
            sys.exit(75)
        if rc != 0:
            sys.exit(f"equivalence.py: error: the relaxation of run {run} failed (exit {rc}; logs/relax_{run}.log)")
    for run in RUNS:
        for variant, sets in VARIANTS.items():
            with open(os.path.join(STUDY, f"run_{run}", "pipeline.json")) as f:
                pipe = json.load(f)
            if START == "relaxed":
                pipe["scene"]["state"] = f"../relax_{run}/relaxed_state.json"
            else:  # the study's final state, read where it is (the engine reads the .gz)
                final = series_path(os.path.join(STUDY, f"run_{run}", "final_state.json"))
                if final is None:
                    sys.exit(f"equivalence.py: error: {os.path.relpath(STUDY, ROOT)} has no final state of run {run}")
                pipe["scene"]["state"] = os.path.relpath(final, os.path.join(out, "pipelines"))
            pipe["protocol"] = {"rates": RATES, "holds": holds, "transient": 0.25, "checkpoint_every": 0.1}
            pipe["output"] = {"compress": True, "precision": 9}
            pipe["description"] = (f"equivalence protocol, variant {variant} ({', '.join(sets) or 'the seed settings'}): "
                                   f"{os.path.basename(STUDY)} run {run}'s pipeline, from its {START} state, rates {RATES}, "
                                   f"holds {holds}")
            for s in sets:
                apply_set(pipe, s)
            target = os.path.join(out, "pipelines", f"{variant}_{run}.json")
            if os.path.exists(target):
                with open(target) as f:
                    old = json.load(f).get("protocol", {}).get("rates")
                if old != RATES:
                    sys.exit(f"equivalence.py: error: {out} holds runs of another protocol (rates {old}); "
                             f"give this one its own --out")
            if any(s.startswith("integrator.") for s in sets):
                # the study's pipelines name the seed preset, which fixes the integrator's values
                pipe.pop("preset", None)
                pipe.pop("preset_applied", None)
            with open(os.path.join(out, "pipelines", f"{variant}_{run}.json"), "w") as f:
                json.dump(pipe, f, indent=1)


def apply_set(pipe, assignment):
    """KEY.PATH=VALUE into the pipeline (list indices as numbers), VALUE as JSON or else text."""
    path, value = assignment.split("=", 1)
    keys = path.split(".")
    node = pipe
    for k in keys[:-1]:
        node = node[int(k)] if isinstance(node, list) else node[k]
    last = keys[-1]
    if isinstance(node, list):
        last = int(last)
    elif last not in node:
        sys.exit(f"equivalence.py: error: {assignment}: the pipeline has no {path}")
    try:
        node[last] = json.loads(value)
    except json.JSONDecodeError:
        node[last] = value


def finished(out, d):
    """A run that has finished: its final state is there, or the folder's manifest lists it (a run
    brought under the results policy keeps neither its state nor its series)."""
    if series_path(os.path.join(d, "final_state.json")):
        return True
    manifest = os.path.join(out, "manifest.json")
    if not os.path.exists(manifest):
        return False
    with open(manifest) as f:
        listed = {r["run"] for r in json.load(f).get("runs", [])}
    return os.path.basename(d) in listed


def command(out, shear, threads, variant, run):
    d = os.path.join(out, f"run_{variant}_{run}")
    if finished(out, d):
        return None
    if os.path.exists(os.path.join(d, "checkpoint.dat")):
        return [shear, "--resume", d, "--threads", str(threads)]
    return [shear, "--config", os.path.join(out, "pipelines", f"{variant}_{run}.json"), "--out", d, "--overwrite",
            "--threads", str(threads)]


def run_all(out, shear, threads, variants, jobs):
    todo = [(v, r) for v in variants for r in RUNS]
    todo = [(v, r, c) for v, r in todo if (c := command(out, shear, threads, v, r))]
    running, failed = [], []
    while (todo and not STOPPING) or running:
        while todo and not STOPPING and len(running) < jobs:
            v, r, cmd = todo.pop(0)
            log = open(os.path.join(out, "logs", f"sweep_{v}_{r}.log"), "a")
            log.write(f"# {time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}: {' '.join(cmd)}\n")
            log.flush()
            p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT)
            CHILDREN.append(p)
            running.append((p, v, r, log, time.time()))
            say(f"started {v} {r} ({len(todo)} waiting)")
        time.sleep(2)
        for item in list(running):
            p, v, r, log, t0 = item
            if p.poll() is None:
                continue
            running.remove(item)
            CHILDREN.remove(p)
            log.close()
            say(f"{v} {r}: exit {p.returncode} after {(time.time() - t0) / 60:.1f} min")
            if p.returncode not in (0, 75):
                failed.append((v, r, p.returncode))
    if STOPPING:
        say("stopped: every run left a checkpoint; run the same command again to resume")
        sys.exit(75)
    return failed


def contrast(run_dir, rate):
    # (the rate label as written, 9 or 10 digits: 1e-7 of the rate tells the rates apart, which
    # differ by 26 % at least)
    fr = [float(r["fraction"]) for r in read_csv(os.path.join(run_dir, "layering.csv"))
          if abs(float(r["wall_shear_rate"]) - rate) <= 1e-7 * rate]
    return layering_contrast(fr)


def rows_of(out, variant, run):
    d = os.path.join(out, f"run_{variant}_{run}")
    if not finished(out, d):
        return None
    rows = read_csv(os.path.join(d, "summary.csv"))
    for r in rows:
        r["layering_contrast"] = contrast(d, float(r["wall_shear_rate"]))
    return rows


# The series a quantity's window mean has a block standard error from (the layering contrast is a
# per-window histogram: none).
SERIES = {"shear_stress": ("wall_stress.csv", "stress_mean"), "foam_shear_rate": ("foam_shear_rate.csv", "foam_shear_rate"),
          "nematic_order": ("deformation.csv", "nematic_order"), "deformation": ("deformation.csv", "deformation")}
SWIRL_SERIES = ("swirl.csv", "correlation_length")


def block_errors(out, variant, run, rows):
    """Per quantity, per hold: the block standard error (8 blocks) of the window's mean, from the
    run's series over each hold's window (after its transient); kept in the run's derived.json.gz
    for when the series are gone. None where the series were removed before it was recorded (the
    first table's runs)."""
    d = os.path.join(out, f"run_{variant}_{run}")
    with open(os.path.join(d, "pipeline.json")) as f:
        proto = json.load(f)["protocol"]
    holds, transient = proto["holds"], proto.get("transient", 0.25)
    ends = [float(r["hold_end_time"]) for r in rows]

    series_of = dict(SERIES, **({SWIRL[0]: SWIRL_SERIES} if SWIRL in QUANTITIES else {}))

    def compute():
        files = {name: read_csv(os.path.join(d, name)) for name in {n for n, _ in series_of.values()}}
        got = {}
        for key, (name, column) in series_of.items():
            series = [(float(r["time"]), float(r[column])) for r in files[name]]
            per = []
            for i, (end, hold) in enumerate(zip(ends, holds)):
                lo = end - hold + transient * hold
                window = [v for t, v in series if lo < t <= end + 1e-12]
                se = block_standard_error(window)
                if key == SWIRL[0]:
                    # the series is in metres, the summary's swirl_length over <d>: their ratio
                    # is the window mean's (one <d> for the whole hold)
                    mean = statistics.mean(window) if window else float("nan")
                    se *= float(rows[i][key]) / mean if mean else float("nan")
                per.append(se)
            got[key] = per
        return got
    try:
        return derived(d, f"equivalence.block_se blocks=8 transient={transient!r}"
                       + (" swirl_over_d" if SWIRL in QUANTITIES else ""),
                       sorted({n for n, _ in series_of.values()}), compute)
    except MissingSeries:
        return None


def speed(out, variant, run):
    """Simulated seconds per wall hour of the run as it ran: its log's closing performance line
    (the whole run; a resumed run's last piece), else the median of its progress lines."""
    path = os.path.join(out, "logs", f"sweep_{variant}_{run}.log")
    rates, whole = [], None
    if os.path.exists(path):
        with open(path, errors="replace") as f:
            for line in f:
                if line.startswith("progress:") and "steps/s" in line:
                    rates.append(float(line.split("steps/s")[0].split()[-1]))
                if "performance:" in line and "simulated s per wall hour" in line:
                    whole = float(line.split("simulated s per wall hour")[0].split(",")[-1])
    if whole is not None:
        return whole
    with open(os.path.join(out, "pipelines", f"{variant}_{run}.json")) as f:
        dt = json.load(f)["integrator"]["dt"]
    return statistics.median(rates) * dt * 3600 if rates else float("nan")


def noise_floor(seed_se, var_se, key, i):
    """Twice the standard error of the difference of the two two-trajectory means at hold i:
    below it a difference is not resolved by these windows, whatever the trajectories' spread
    (which can be far smaller, where both trajectories do the same thing, as a plug sliding on
    its wall films). NaN when a run's block errors were not recorded."""
    try:
        s = [seed_se[r][key][i] for r in RUNS]
        x = [var_se[r][key][i] for r in RUNS]
    except (TypeError, KeyError, IndexError):
        return float("nan")
    if any(e is None for e in s + x):
        return float("nan")
    mean_se = lambda e: (e[0] ** 2 + e[1] ** 2) ** 0.5 / 2  # noqa: E731  (the mean of two trajectories)
    return 2 * (mean_se(s) ** 2 + mean_se(x) ** 2) ** 0.5


def pair_bound(seed_se, var_se, key, i, run, spread):
    """One trajectory's bound in a paired protocol: the larger of the seeds' spread and twice the
    standard error of the difference of its two window means (NaN without block errors)."""
    try:
        a, b = seed_se[run][key][i], var_se[run][key][i]
    except (TypeError, KeyError, IndexError):
        return spread
    if a is None or b is None:
        return spread
    return max(spread, 2 * (a * a + b * b) ** 0.5)


def table(out, variants):
    seed = {r: rows_of(out, "seed", r) for r in RUNS}
    lines, csv_rows, fails = [], [], []
    if any(v is None for v in seed.values()):
        return ["the seed variant has not finished: no table yet"], [], []
    # the seed's first two rows against the study's own summary (the top protocol's holds are its own)
    for run in RUNS if START == "relaxed" else []:
        ref_path = os.path.join(STUDY, f"run_{run}", "summary.csv")
        if os.path.exists(ref_path):
            ref = read_csv(ref_path)[:2]
            same = all(a[k] == b[k] for a, b in zip(ref, seed[run][:2]) for k in ("shear_stress", "nematic_order", "deformation"))
            lines.append(f"seed {run}: first two holds {'equal' if same else 'DIFFER FROM'} the top-decade study's "
                         f"summary ({seed[run][0]['shear_stress']} / {ref[0]['shear_stress']} Pa at 116 1/s)")
    seed_se = {r: block_errors(out, "seed", r, seed[r]) for r in RUNS}
    head = "| variant | wall rate (1/s) | " + " | ".join(f"{lab}: diff (bound)" for _, lab in QUANTITIES) + " | passes |"
    lines += ["", head, "|" + "---|" * (len(QUANTITIES) + 3)]
    for v in variants:
        rows = {r: rows_of(out, v, r) for r in RUNS}
        if any(x is None for x in rows.values()):
            lines.append(f"| {v} | not run yet | " + " | ".join("" for _ in QUANTITIES) + " | |")
            continue
        var_se = {r: block_errors(out, v, r, rows[r]) for r in RUNS}
        for i, rate in enumerate(RATES):
            cells, ok = [], True
            rec = {"variant": v, "wall_shear_rate": rate}
            for key, lab in QUANTITIES:
                s = [float(seed[r][i][key]) for r in RUNS]
                x = [float(rows[r][i][key]) for r in RUNS]
                ms, mx = statistics.mean(s), statistics.mean(x)
                diff = mx - ms
                # Paired (every variant from the seed's own states): the variant's spread is no
                # bound, since it holds the variant's own effect on each trajectory.
                spread = abs(s[0] - s[1]) if PAIRED else max(abs(s[0] - s[1]), abs(x[0] - x[1]))
                floor = noise_floor(seed_se, var_se, key, i)
                bound = max(spread, floor) if floor == floor else spread
                if PAIRED:  # the shift a paired protocol allows each trajectory, so their mean too
                    bound = max(bound, RESOLUTION * abs(statistics.mean(s)))
                good = abs(diff) <= bound or bound != bound  # (a quantity a hold cannot give: n/a)
                rel = diff / ms * 100 if ms else float("nan")
                pct = (lambda q: q / abs(ms) * 100) if ms else (lambda q: float("nan"))
                noise = f"; 2 SE {pct(floor):.1f} %" if floor == floor else ""
                cell = f"{rel:+.1f} % ({pct(spread):.1f} %{noise})"
                if PAIRED:
                    # each trajectory against its own seed run: within the seeds' spread or twice
                    # the standard error of that one difference
                    per = [max(pair_bound(seed_se, var_se, key, i, r, spread), RESOLUTION * abs(s[k]))
                           for k, r in enumerate(RUNS)]
                    good_runs = [abs(x[k] - s[k]) <= per[k] or per[k] != per[k] for k in range(len(RUNS))]
                    good &= all(good_runs)
                    cell += ("; per run " + " / ".join(f"{(x[k] - s[k]) / abs(s[k]) * 100 if s[k] else float('nan'):+.1f}"
                                                       for k in range(len(RUNS)))
                             + " % (" + " / ".join(f"{per[k] / abs(s[k]) * 100 if s[k] else float('nan'):.1f}"
                                                  for k in range(len(RUNS))) + " %)")
                    rec.update({f"{key}_per_run_diff": [x[k] - s[k] for k in range(len(RUNS))],
                                f"{key}_per_run_bound": per})
                ok &= good or v == "seed"
                cells.append(cell + ("" if good else " **out**"))
                rec.update({f"{key}_seed": ms, f"{key}_variant": mx, f"{key}_diff": diff, f"{key}_spread": spread,
                            f"{key}_noise_floor": floor, f"{key}_bound": bound})
            if i == 1 and START == "relaxed":  # run IV's transition: S rises from 116 to 92.1 1/s
                rise = float(rows["IV"][1]["nematic_order"]) - float(rows["IV"][0]["nematic_order"])
                rec["transition_rise_IV"] = rise
                ok &= rise > MIN_RISE
                cells[2] += f"; IV's rise {rise:+.3f}"
            rec["passes"] = ok
            rec["sim_s_per_wall_hour"] = statistics.mean(speed(out, v, r) for r in RUNS)
            csv_rows.append(rec)
            if not ok:
                fails.append((v, rate))
            lines.append(f"| {v} | {rate:.4g} | " + " | ".join(cells) + f" | {'yes' if ok else 'NO'} |")
        lines.append(f"| {v} | speed | {csv_rows[-1]['sim_s_per_wall_hour']:.2f} simulated s per wall hour per run, "
                     f"as run (the logs' performance lines; not a quiet benchmark) | | | | | |")
    return lines, csv_rows, fails


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", required=True)
    ap.add_argument("--variant", action="append", choices=sorted(VARIANTS), help="default: all, seed first")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--threads", type=int, default=1, help="threads per run")
    ap.add_argument("--shear", default=os.path.join(ROOT, "build", "shear"))
    ap.add_argument("--protocol", choices=sorted(PROTOCOLS), default="top",
                    help="top: 116 -> 11.6 1/s from the relaxed states; low: 3.67 and 1.16 1/s from the "
                    "top-decade study's final states; poly_low: 1.16 and 0.5 1/s from the polydisperse "
                    "study's lognormal 0.35 foams' final states")
    ap.add_argument("--holds", help="seconds per rate (top: 2,2,1,1 at 116, 92.1, 36.7 and 11.6 1/s; "
                    "low: 1,2 at 3.67 and 1.16 1/s; poly_low: 2,2 at 1.16 and 0.5 1/s)")
    ap.add_argument("--table-only", action="store_true", help="run nothing; the table of what has finished")
    a = ap.parse_args()
    variants = a.variant or ["seed", "fast", "soft8", "every2"]
    if "seed" not in variants:
        variants = ["seed"] + variants
    global RATES, START, PAIRED, STUDY, RUNS
    RATES, START = PROTOCOLS[a.protocol]["rates"], PROTOCOLS[a.protocol]["start"]
    STUDY, RUNS = PROTOCOLS[a.protocol]["study"], PROTOCOLS[a.protocol]["runs"]
    if PROTOCOLS[a.protocol].get("swirl"):
        QUANTITIES.append(SWIRL)
    PAIRED = START == "final"
    a.holds = a.holds or PROTOCOLS[a.protocol]["holds"]
    holds = [float(h) for h in a.holds.split(",")]
    if len(holds) != len(RATES) or min(holds) <= 0:
        sys.exit(f"equivalence.py: error: --holds {a.holds}: give {len(RATES)} positive holds")
    out = os.path.abspath(a.out)
    signal.signal(signal.SIGTERM, on_signal)
    signal.signal(signal.SIGINT, on_signal)
    failed = []
    if not a.table_only:
        if not os.path.exists(a.shear):
            sys.exit(f"equivalence.py: error: {a.shear}: no such program (scripts/build.sh)")
        prepare(out, a.shear, a.threads, holds)
        failed = run_all(out, a.shear, a.threads, variants, a.jobs)
    lines, rows, fails = table(out, variants)
    text = "\n".join(lines)
    print(text)
    if rows:
        with open(os.path.join(out, "table.md"), "w") as f:
            f.write(text + "\n")
        with open(os.path.join(out, "table.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(dict.fromkeys(k for r in rows for k in r)))
            w.writeheader()
            w.writerows(rows)
    for v, r, rc in failed:
        print(f"equivalence.py: {v} {r} stopped with exit {rc} (its log: logs/sweep_{v}_{r}.log)", file=sys.stderr)
    sys.exit(1 if fails or failed else 0)


if __name__ == "__main__":
    main()
