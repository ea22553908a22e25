#!/usr/bin/python3
"""The outputs read back by the clients users open them with (issue 12): a tiny shear sweep's
.vtp snapshots by VTK's own XML reader (Debian's python3-vtk9) and its CSV files by pandas
(python3-pandas). Exits 77 (ctest: skipped) when either is not installed;
scripts/ci-checks.sh readback installs both and runs it.

  tests/readback.py SHEAR_EXE WORK_DIR

Checks, with the expected values from the pipeline and the state file, not from the readers:
  * every CSV parses with pandas (comment="#"), every column numeric, no missing values, the
    step/time columns increasing, summary.csv one row per rate;
  * every snapshot listed in snapshots.pvd exists and VTK reads it without an error, with one
    polygon per bubble, two wall lines, and one point per node; the snapshot at the final step
    has the final state's node positions (final_state.json) to within float32 rounding.
"""
import json
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

try:
    import pandas as pd
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError as e:
    print(f"skipped: {e} (install python3-pandas python3-vtk9)")
    sys.exit(77)

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tiny_sweep import BUBBLES, NODES, tiny_sweep  # noqa: E402

CONFIG = tiny_sweep(observables=[{"type": "wall_stress", "every": 50},
                                 {"type": "velocity_profile", "every": 50, "bins": 6},
                                 {"type": "deformation", "every": 50},
                                 {"type": "snapshots", "every": 2000}])


class ErrorCatcher:
    def __init__(self):
        self.errors = []

    def __call__(self, obj, event):
        self.errors.append(event)


def compressed_readback(shear, work, plain):
    """The same run written compressed at 9 digits (output.compress, output.precision), stopped
    half-way and resumed, so that each series is two gzip members: pandas reads every .csv.gz as it
    is, and it holds the plain run's rows, step and time equal, the rest to 9 digits."""
    cfg = dict(CONFIG, output={"compress": True, "precision": 9})
    path = os.path.join(work, "tiny_gz.json")
    with open(path, "w") as f:
        json.dump(cfg, f)
    out = os.path.join(work, "run_gz")
    half = int(sum(CONFIG["protocol"].get("holds", [CONFIG["protocol"]["hold"]] * len(CONFIG["protocol"]["rates"])))
               / CONFIG["integrator"]["dt"] * 0.4)  # inside the first hold
    r1 = subprocess.run([shear, "--config", path, "--out", out, "--threads", "1", "--stop-at-step", str(half)],
                        capture_output=True, text=True)
    r2 = subprocess.run([shear, "--resume", out, "--threads", "1"], capture_output=True, text=True)
    if r1.returncode not in (0, 75) or r2.returncode != 0:
        return [f"the compressed run failed: {r1.stderr[-300:]} {r2.stderr[-300:]}"]
    bad, seen = [], 0
    for name in sorted(os.listdir(out)):
        if not name.endswith(".csv.gz"):
            continue
        seen += 1
        gz = pd.read_csv(os.path.join(out, name), comment="#")
        ref = pd.read_csv(os.path.join(plain, name[:-3]), comment="#")
        if list(gz.columns) != list(ref.columns) or len(gz) != len(ref):
            bad.append(f"{name}: {len(gz)} rows of {list(gz.columns)[:3]}..., the plain run's {len(ref)}")
            continue
        for col in gz.columns:
            a, b = gz[col].to_numpy(), ref[col].to_numpy()
            exact = col in ("step", "time")
            # 9 significant digits: a relative difference of at most 5e-9 (and 1e-300 for zeros)
            off = abs(a - b) > (0 if exact else 5.000001e-9 * abs(b) + 1e-300)
            if off.any():
                bad.append(f"{name}: column {col} differs from the plain run's beyond "
                           f"{'nothing' if exact else '9 digits'} in {int(off.sum())} rows")
    if seen < 4:
        bad.append(f"{out}: only {seen} .csv.gz series")
    return bad


def main():
    shear, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    cfg = os.path.join(work, "tiny.json")
    with open(cfg, "w") as f:
        json.dump(CONFIG, f)
    out = os.path.join(work, "run")
    r = subprocess.run([shear, "--config", cfg, "--out", out, "--threads", "1"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stderr, file=sys.stderr)
        return 1
    bad = []

    for name in sorted(os.listdir(out)):
        if not name.endswith(".csv"):
            continue
        df = pd.read_csv(os.path.join(out, name), comment="#")
        if df.empty:
            bad.append(f"{name}: no rows")
            continue
        for col in df.columns:
            if not pd.api.types.is_numeric_dtype(df[col]):
                bad.append(f"{name}: column {col} is {df[col].dtype}, not numeric")
        missing = df.isna()
        if name == "velocity_profile.csv":
            # A bin no bubble centre visited has no mean: written "nan" with samples 0
            # (docs/shear.md), which pandas must read as missing, and nowhere else.
            if not (missing["vx_mean"] == (df["samples"] == 0)).all():
                bad.append(f"{name}: vx_mean missing where samples > 0 or present where 0")
            missing = missing.drop(columns=["vx_mean"])
        if missing.any().any():
            bad.append(f"{name}: missing values in {list(missing.columns[missing.any()])}")
        for col in ("step", "time"):
            if col in df.columns and not (df[col].diff().dropna() > 0).all():
                bad.append(f"{name}: {col} not increasing")
        if name == "summary.csv" and len(df) != len(CONFIG["protocol"]["rates"]):
            bad.append(f"summary.csv: {len(df)} rows for {len(CONFIG['protocol']['rates'])} rates")

    bad += compressed_readback(shear, work, out)

    with open(os.path.join(out, "final_state.json")) as f:
        final = json.load(f)
    pvd = ET.parse(os.path.join(out, "snapshots.pvd")).getroot()
    sets = pvd.findall("./Collection/DataSet")
    if not sets:
        bad.append("snapshots.pvd lists no data sets")
    final_checked = False
    for ds in sets:
        path = os.path.join(out, ds.get("file"))
        if not os.path.exists(path):
            bad.append(f"snapshots.pvd names {ds.get('file')}, which does not exist")
            continue
        reader = vtk.vtkXMLPolyDataReader()
        catcher = ErrorCatcher()
        reader.AddObserver("ErrorEvent", catcher)
        reader.GetExecutive().AddObserver("ErrorEvent", catcher)
        reader.SetFileName(path)
        reader.Update()
        poly = reader.GetOutput()
        if catcher.errors or poly is None:
            bad.append(f"{ds.get('file')}: VTK reported {catcher.errors}")
            continue
        if poly.GetNumberOfPolys() != BUBBLES:
            bad.append(f"{ds.get('file')}: {poly.GetNumberOfPolys()} polygons, expected {BUBBLES}")
        if poly.GetNumberOfLines() != 2:
            bad.append(f"{ds.get('file')}: {poly.GetNumberOfLines()} lines, expected 2 walls")
        pts = vtk_to_numpy(poly.GetPoints().GetData())
        if pts.shape[0] < BUBBLES * NODES:
            bad.append(f"{ds.get('file')}: {pts.shape[0]} points for {BUBBLES * NODES} nodes")
        step = int(os.path.basename(path).split("_")[1].split(".")[0])
        if step == final["step"]:
            xs = [x for b in final["bubbles"] for x in b["x"]]
            ys = [y for b in final["bubbles"] for y in b["y"]]
            worst = max(max(abs(pts[k][0] - xs[k]), abs(pts[k][1] - ys[k])) for k in range(len(xs)))
            # Positions are ~1e-2 m; float32 keeps 24 bits, so ~1e-9 m; a wrong node order or an
            # unwrapped coordinate would be off by ~1e-3 m.
            if worst > 1e-8:
                bad.append(f"{ds.get('file')}: points differ from final_state.json by {worst:.3g} m")
            final_checked = True
    if not final_checked:
        bad.append(f"no snapshot at the final step {final['step']}")
    for b in bad:
        print(b, file=sys.stderr)
    if not bad:
        print(f"{len(sets)} snapshots read by VTK {vtk.vtkVersion.GetVTKVersion()}, "
              f"CSV files by pandas {pd.__version__}: as expected")
        shutil.rmtree(work, ignore_errors=True)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
