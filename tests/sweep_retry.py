#!/usr/bin/python3
"""workflow/scripts/sweep.sh's retry of a fold, with a stand-in for the shear binary that records
its command lines and stops as told (exit 3 with a last valid state, as the engine does at a
blow-up; 0 with a final state; or 75 on SIGTERM):
  - a break-up pipeline that blows up twice, then runs: three tries, the second and third with
    --perturb 1 and --perturb 2, from the previous checkpoint (checkpoint.prev.dat, moved into
    place) where there is one and from the start where not, every try with
    --keep-previous-checkpoint; both last valid states kept in retries/, one row each in retries/retries.csv; exit 0;
  - a later call on the same run folder that blows up once more gets seed 3 (no seed repeats);
  - DYSMAL_FOLD_RETRIES=1 and two blow-ups: exit 3 after one retry;
  - a pipeline without break-up: a blow-up is passed on at once (exit 3, one try, no retries/);
  - a SIGTERM to sweep.sh reaches the run, whose exit status (75) sweep.sh returns;
  - a run folder with a packed checkpoint (checkpoint.dat.gz, as a fresh clone has it) resumes
    from its decoded bytes; a checkpoint.dat of its own wins over the .gz; a .gz that does not
    decode stops the sweep with an error and no try (it must not start the run over).
  sweep_retry.py WORKDIR"""
import gzip
import os
import shutil
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SWEEP = os.path.join(ROOT, "workflow", "scripts", "sweep.sh")

FAKE = r"""#!/usr/bin/env bash
# args: like shear's; behaviour from $FAKE_PLAN (one word per call: fold, fold-nockpt, ok, term)
dir=""
prev=""
for a in "$@"; do
  if [ "$prev" = "--out" ] || [ "$prev" = "--resume" ]; then dir=$a; fi
  prev=$a
done
echo "$*" >> "$FAKE_CALLS"
n=$(wc -l < "$FAKE_CALLS")
what=$(echo $FAKE_PLAN | cut -d' ' -f$n)
case "$what" in
  fold) echo '{}' > "$dir/last_valid_state.json"; echo '0' > "$dir/checkpoint.dat"
        echo '{}' > "$dir/checkpoint.prev.dat"
        echo "[error] run stopped at step 4007$n, t = 0.0400$n s: bubble 265 folded"; exit 3 ;;
  fold-nockpt) echo '{}' > "$dir/last_valid_state.json"; rm -f "$dir/checkpoint.dat"
        echo "[error] run stopped at step 123, t = 0.000123 s: bubble 7 folded"; exit 3 ;;
  ok) echo '{}' > "$dir/final_state.json"; exit 0 ;;
  term) trap 'echo "stopped by SIGTERM"; exit 75' TERM; echo "running"; while :; do sleep 0.05; done ;;
esac
"""


def setup(work, name, breakup):
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    fake = os.path.join(d, "fake_shear")
    open(fake, "w").write(FAKE)
    os.chmod(fake, 0o755)
    pipe = os.path.join(d, "pipeline.json")
    post = '[{"type": "redistribute"}, {"type": "breakup", "critical_capillary": 0.6}]' if breakup else '[]'
    open(pipe, "w").write('{"post_step": ' + post + '}')
    return d, fake, pipe


def run(d, fake, pipe, plan, env_extra=None, calls_name="calls.txt"):
    env = dict(os.environ, FAKE_PLAN=plan, FAKE_CALLS=os.path.join(d, calls_name), **(env_extra or {}))
    p = subprocess.run([SWEEP, fake, pipe, os.path.join(d, "run"), "1"], env=env, capture_output=True, text=True)
    calls_path = os.path.join(d, calls_name)
    calls = open(calls_path).read().splitlines() if os.path.exists(calls_path) else []
    return p.returncode, calls, p.stdout + p.stderr


def check(ok, what, detail=""):
    if not ok:
        print("FAIL:", what, detail)
        sys.exit(1)
    print("ok:", what)


def main():
    work = sys.argv[1]
    os.makedirs(work, exist_ok=True)

    d, fake, pipe = setup(work, "breakup", True)
    rc, calls, out = run(d, fake, pipe, "fold-nockpt fold ok")
    check(rc == 0 and len(calls) == 3, "two blow-ups, then a run: three tries, exit 0", f"rc {rc} calls {calls}\n{out}")
    check("--config" in calls[0] and "--perturb" not in calls[0], "the first try starts without a perturbation", calls[0])
    check("--config" in calls[1] and calls[1].endswith("--perturb 1"),
          "the second starts over (no checkpoint) with --perturb 1", calls[1])
    check("--resume" in calls[2] and calls[2].endswith("--perturb 2"),
          "the third resumes from the checkpoint with --perturb 2", calls[2])
    check(all("--keep-previous-checkpoint" in c for c in calls), "every try keeps the previous checkpoint")
    ck = os.path.join(d, "run")
    check(open(os.path.join(ck, "checkpoint.dat")).read().strip() == "{}" and not os.path.exists(
        os.path.join(ck, "checkpoint.prev.dat")), "the retry went back to the previous checkpoint (moved into place)")
    retries = os.path.join(d, "run", "retries")
    kept = sorted(f for f in os.listdir(retries) if f.startswith("last_valid_state"))
    check(kept == ["last_valid_state.1.json", "last_valid_state.2.json"], "both last valid states kept", str(kept))
    rows = open(os.path.join(retries, "retries.csv")).read().splitlines()
    check(len(rows) == 3 and rows[1].split(",")[1:3] == ["1", "start"]
          and rows[2].split(",")[1:3] == ["2", "previous checkpoint"],
          "retries.csv has one row per retry, with its seed and where it went back to", str(rows))
    check("step 123 t 0.000123" in rows[1] and "step 40072 t 0.04002" in rows[2],
          "each row names where the stopped try stopped", str(rows))
    os.remove(os.path.join(d, "run", "final_state.json"))
    rc, calls, out = run(d, fake, pipe, "fold ok", calls_name="calls2.txt")
    check(rc == 0 and calls[1].endswith("--perturb 3"), "a later call's retry gets the next seed, 3", str(calls))

    d, fake, pipe = setup(work, "limit", True)
    rc, calls, out = run(d, fake, pipe, "fold fold ok", env_extra={"DYSMAL_FOLD_RETRIES": "1"})
    check(rc == 3 and len(calls) == 2, "DYSMAL_FOLD_RETRIES=1: exit 3 after one retry", f"rc {rc} calls {calls}")

    d, fake, pipe = setup(work, "plain", False)
    rc, calls, out = run(d, fake, pipe, "fold ok")
    check(rc == 3 and len(calls) == 1 and not os.path.exists(os.path.join(d, "run", "retries")),
          "without break-up a blow-up is passed on at once", f"rc {rc} calls {calls}")

    d, fake, pipe = setup(work, "term", True)
    env = dict(os.environ, FAKE_PLAN="term", FAKE_CALLS=os.path.join(d, "calls.txt"))
    p = subprocess.Popen([SWEEP, fake, pipe, os.path.join(d, "run"), "1"], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log = os.path.join(d, "run", "sweep.log")
    for _ in range(200):  # until the run is up
        if os.path.exists(log) and "running" in open(log).read():
            break
        time.sleep(0.05)
    p.send_signal(signal.SIGTERM)
    rc = p.wait(timeout=20)
    time.sleep(0.2)
    check(rc == 75 and "stopped by SIGTERM" in open(log).read(), "a SIGTERM reaches the run and its status (75) is returned",
          f"rc {rc}")

    for case, files in [("packed", {"checkpoint.dat.gz": gzip.compress(b"PACKED\n")}),
                        ("both", {"checkpoint.dat.gz": gzip.compress(b"PACKED\n"), "checkpoint.dat": b"OWN\n"}),
                        ("corrupt", {"checkpoint.dat.gz": b"not gzip at all"})]:
        d, fake, pipe = setup(work, case, False)
        rd = os.path.join(d, "run")
        os.makedirs(rd)
        for n, b in files.items():
            open(os.path.join(rd, n), "wb").write(b)
        rc, calls, out = run(d, fake, pipe, "ok")
        ck = os.path.join(rd, "checkpoint.dat")
        if case == "corrupt":
            check(rc != 0 and not calls and "does not decode" in out and not os.path.exists(ck),
                  "a packed checkpoint that does not decode stops the sweep before any try", f"rc {rc} calls {calls}\n{out}")
            continue
        want = b"PACKED\n" if case == "packed" else b"OWN\n"
        check(rc == 0 and len(calls) == 1 and "--resume" in calls[0] and open(ck, "rb").read() == want,
              f"{case}: the run resumes from " + ("the packed checkpoint's bytes" if case == "packed" else "its own checkpoint.dat"),
              f"rc {rc} calls {calls}\n{out}")


if __name__ == "__main__":
    main()
