#!/usr/bin/python3
"""scripts/equivalence.py's verdicts on made-up runs whose answer is known (docs/performance.md,
"Round 4"): run folders written here by hand, with the summary and layering tables the script
reads, and no series (so the bounds are the trajectories' spread and the 0.5 % resolution of a
paired protocol, not the windows' noise). The script is run with --table-only.

- paired (--protocol low): a variant 0.2 % off the seed on both trajectories passes (exit 0); the
  same with one trajectory's stress 2 % off at 1.16 1/s fails there, and only there (exit 1);
- paired (--protocol poly_low): the swirl length is a quantity: 3 % off on one trajectory fails;
- unpaired (--protocol top): a variant inside every spread fails when run IV's S no longer rises
  by MIN_RISE from 116 to 92.1 1/s (the transition lost).

  tests/equivalence_check.py WORK_DIR
"""
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(HERE, "..", "scripts", "equivalence.py")
sys.path.insert(0, os.path.join(HERE, "..", "scripts"))
import equivalence  # noqa: E402  (its protocols' rates, to the digit)

FAILS = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        FAILS.append(what)


def write_run(out, variant, run, rows, rates):
    """A finished run folder: summary.csv (one row per rate), a flat layering.csv, pipeline.json."""
    d = os.path.join(out, f"run_{variant}_{run}")
    os.makedirs(d, exist_ok=True)
    cols = ["wall_shear_rate", "shear_stress", "foam_shear_rate", "nematic_order", "deformation",
            "swirl_length", "hold_end_time"]
    with open(os.path.join(d, "summary.csv"), "w") as f:
        f.write("# dysmal summary pipeline_hash=0\n" + ",".join(cols) + "\n")
        for i, (rate, r) in enumerate(zip(rates, rows)):
            f.write(",".join(repr(v) for v in [rate, r["stress"], r["rate"], r["S"], r["ab"], r["swirl"], i + 1.0]) + "\n")
    with open(os.path.join(d, "layering.csv"), "w") as f:
        f.write("# dysmal layering pipeline_hash=0\nwall_shear_rate,y,fraction\n")
        for rate in rates:
            for k, frac in enumerate([0.2, 0.3, 0.5]):
                f.write(f"{rate!r},{k},{frac}\n")
    with open(os.path.join(d, "pipeline.json"), "w") as f:
        json.dump({"protocol": {"holds": [1.0] * len(rates), "transient": 0.25}, "integrator": {"dt": 1e-6}}, f)
    open(os.path.join(d, "final_state.json"), "w").close()
    os.makedirs(os.path.join(out, "pipelines"), exist_ok=True)
    with open(os.path.join(out, "pipelines", f"{variant}_{run}.json"), "w") as f:
        json.dump({"integrator": {"dt": 1e-6}}, f)


def base_rows(n, scale):
    return [{"stress": 2.0 * scale / (k + 1), "rate": 1.0 * scale, "S": 0.9, "ab": 0.2, "swirl": 1.5}
            for k in range(n)]


def scaled(rows, factor, key=None, at=None):
    out = []
    for k, r in enumerate(rows):
        r = dict(r)
        for q in (r if key is None else [key]):
            if at is None or k == at:
                r[q] *= factor
        out.append(r)
    return out


def table(out, protocol, variant):
    p = subprocess.run([sys.executable, SCRIPT, "--out", out, "--protocol", protocol, "--variant", variant,
                        "--table-only"], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def row_of(text, variant, rate_label):
    return next((line for line in text.splitlines() if line.startswith(f"| {variant} | {rate_label} |")), "")


def main():
    work = sys.argv[1]
    shutil.rmtree(work, ignore_errors=True)
    runs = ["III", "IV"]

    # paired, low protocol: 3.67 and 1.16 1/s; the seeds 0.1 % apart
    rates = equivalence.PROTOCOLS["low"]["rates"]
    seed = {"III": base_rows(2, 1.0), "IV": base_rows(2, 1.001)}
    for case, variant_rows, expect in [
        ("close", {r: scaled(seed[r], 1.002) for r in runs}, 0),
        ("off", {"III": scaled(scaled(seed["III"], 1.002), 1.02 / 1.002, "stress", 1), "IV": scaled(seed["IV"], 1.002)}, 1),
    ]:
        out = os.path.join(work, f"low_{case}")
        for r in runs:
            write_run(out, "seed", r, seed[r], rates)
            write_run(out, "fast", r, variant_rows[r], rates)
        rc, text, err = table(out, "low", "fast")
        check(rc == expect, f"low, {case}: exit {rc} (expected {expect}){'; ' + err.strip()[-300:] if rc not in (0, 1) else ''}")
        first, second = row_of(text, "fast", "3.668"), row_of(text, "fast", "1.16")
        if case == "close":
            check(first.endswith("| yes |") and second.endswith("| yes |"), "low, close: both rates pass")
        else:
            check(first.endswith("| yes |"), "low, off: 3.67 1/s still passes")
            check(second.endswith("| NO |") and "**out**" in second.split("|")[3],
                  f"low, off: 1.16 1/s fails in the stress column ({second[:160]})")

    # paired, poly_low: the swirl length is the sixth quantity
    rates = equivalence.PROTOCOLS["poly_low"]["rates"]
    runs_p = equivalence.PROTOCOLS["poly_low"]["runs"]
    out = os.path.join(work, "poly_swirl")
    seedp = {runs_p[0]: base_rows(2, 1.0), runs_p[1]: base_rows(2, 1.001)}
    for r in runs_p:
        write_run(out, "seed", r, seedp[r], rates)
    write_run(out, "fast_every4", runs_p[0], scaled(seedp[runs_p[0]], 1.03, "swirl", 0), rates)
    write_run(out, "fast_every4", runs_p[1], seedp[runs_p[1]], rates)
    rc, text, err = table(out, "poly_low", "fast_every4")
    check(rc == 1, f"poly_low, swirl 3 % off: exit {rc} (expected 1)")
    first = row_of(text, "fast_every4", "1.16")
    check("swirl length" in text and first.endswith("| NO |") and "**out**" in first.split("|")[-3],
          f"poly_low: the swirl length's column fails at 1.16 1/s ({first[-120:]})")
    check(row_of(text, "fast_every4", "0.5").endswith("| yes |"), "poly_low: 0.5 1/s passes")

    # unpaired, top protocol: every quantity within the spread, but run IV's S rise lost
    rates = equivalence.PROTOCOLS["top"]["rates"]
    out = os.path.join(work, "top_transition")
    seedt = {r: base_rows(4, 1.0 if r == "III" else 1.05) for r in runs}
    seedt["IV"][0]["S"], seedt["IV"][1]["S"] = 0.84, 0.90  # the seed's rise: +0.06
    for r in runs:
        write_run(out, "seed", r, seedt[r], rates)
    lost = {r: [dict(x) for x in seedt[r]] for r in runs}
    lost["IV"][1]["S"] = 0.86  # +0.02: under MIN_RISE; within the S spread (0.84-0.90 against III's 0.9)
    for r in runs:
        write_run(out, "fast", r, lost[r], rates)
    rc, text, err = table(out, "top", "fast")
    check(rc == 1, f"top, transition lost: exit {rc} (expected 1)")
    row = row_of(text, "fast", "92.14")
    check(row.endswith("| NO |") and "IV's rise +0.020" in row and "**out**" not in row,
          f"top: 92.1 1/s fails on the rise alone ({row[:200]})")
    print(f"equivalence_check: {len(FAILS)} failed")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())
