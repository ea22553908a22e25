#!/usr/bin/python3
"""A snapshot's bubbles coloured by their non-affine speed (issue 22's picture of the swirls).

  /usr/bin/python3 scripts/plot_nonaffine.py SNAPSHOT.vtp [--bins 20] [--out PNG]

Reads one snapshot written by the `snapshots` observable (VTK PolyData: the bubbles' outlines
as polygons, the node velocities as point data, the two walls as lines). For each bubble: its
centroid (the polygon's), its velocity (the mean of its nodes', as the engine's
bubble_mean_velocity), and its non-affine velocity, that velocity minus the mean flow at its
height. The mean flow is made as the `swirl` observable makes it (observables/Swirl.h,
nonaffine_velocities): the mean x-velocity of the bubbles in each of `bins` horizontal bins
between the walls, placed at their mean height and interpolated linearly between bins. The
figure fills each bubble with its non-affine speed over the walls' relative speed, draws the
non-affine velocities as arrows, and gives their rms in its title; the same rms is printed, and
equals the `nonaffine_speed` column of swirl.csv for a sample at the same step.
"""
import argparse
import bisect
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from dysmal.io import read_snapshot  # noqa: E402  (pure Python: no build needed)


def read(path):
    """Points, point velocities, the bubbles' polygons, the walls' heights and the walls' x range
    of a snapshot (.vtp or .vtp.gz; the package's reader, dysmal.io.read_snapshot)."""
    try:
        snap = read_snapshot(path)
    except ValueError as e:
        sys.exit(f"plot_nonaffine.py: error: {e}")
    points = [(float(x), float(y)) for x, y in snap.points]
    if "velocity" not in snap.point:
        sys.exit(f"plot_nonaffine.py: error: {path} has no point velocities")
    velocity = [(float(v[0]), float(v[1])) for v in snap.point["velocity"]]
    rings = [[int(i) for i in ring] for ring in snap.polygons]
    lines = [[int(i) for i in line] for line in snap.lines]
    if len(lines) != 2:
        sys.exit(f"plot_nonaffine.py: error: {path}: {len(lines)} wall lines, the swirl needs two walls")
    walls = sorted(points[line[0]][1] for line in lines)
    xs = [points[i][0] for line in lines for i in line]
    return points, velocity, rings, walls, (min(xs), max(xs))


def centroid(poly):
    a = cx = cy = 0.0
    for (x0, y0), (x1, y1) in zip(poly, poly[1:] + poly[:1]):
        c = x0 * y1 - x1 * y0
        a += c
        cx += (x0 + x1) * c
        cy += (y0 + y1) * c
    return cx / (3 * a), cy / (3 * a)


def nonaffine(centres, vels, y0, y1, bins):
    """As observables/Swirl.cc's nonaffine_velocities."""
    h = (y1 - y0) / bins
    s, sy, n = [0.0] * bins, [0.0] * bins, [0] * bins
    for (x, y), (vx, _) in zip(centres, vels):
        k = min(max(int((y - y0) / h), 0), bins - 1)
        s[k] += vx
        sy[k] += y
        n[k] += 1
    ny = [sy[k] / n[k] for k in range(bins) if n[k]]
    nu = [s[k] / n[k] for k in range(bins) if n[k]]
    out = []
    for (x, y), (vx, vy) in zip(centres, vels):
        flow = nu[0] if nu else 0.0
        if len(ny) >= 2:
            k = min(max(bisect.bisect_right(ny, y), 1), len(ny) - 1)
            w = (y - ny[k - 1]) / (ny[k] - ny[k - 1])
            flow = nu[k - 1] + w * (nu[k] - nu[k - 1])
        out.append((vx - flow, vy))
    return out


def box_axes(ax, y0, y1, xmin, xmax):
    """The walls as lines and the periodic box's extent, in mm, at equal scale."""
    for y in (y0, y1):
        ax.axhline(y * 1e3, color="k", lw=1)
    ax.set_xlim(xmin * 1e3, xmax * 1e3)
    ax.set_ylim(y0 * 1e3 - 0.2, y1 * 1e3 + 0.2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("snapshot")
    ap.add_argument("--bins", type=int, default=20, help="bins of the mean flow (the swirl observable's default)")
    ap.add_argument("--wall-speed", type=float, default=None,
                    help="the walls' relative speed (m/s) for the colour scale; default: the rms speed scale")
    ap.add_argument("--out", default=None, help="PNG to write (default: SNAPSHOT with _nonaffine.png)")
    a = ap.parse_args()
    if a.bins < 2:
        sys.exit("plot_nonaffine.py: error: --bins must be at least 2")
    points, velocity, rings, (y0, y1), (xmin, xmax) = read(a.snapshot)
    centres, vels, polys = [], [], []
    for ring in rings:
        poly = [points[i] for i in ring]
        polys.append([(x * 1e3, y * 1e3) for x, y in poly])
        centres.append(centroid(poly))
        vs = [velocity[i] for i in ring]
        vels.append((sum(v[0] for v in vs) / len(vs), sum(v[1] for v in vs) / len(vs)))
    u = nonaffine(centres, vels, y0, y1, a.bins)
    speed = [math.hypot(*w) for w in u]
    rms = math.sqrt(sum(s * s for s in speed) / len(speed))
    scale = a.wall_speed if a.wall_speed else max(speed)
    out = a.out or os.path.splitext(a.snapshot)[0] + "_nonaffine.png"
    if os.path.exists(out):
        sys.exit(f"plot_nonaffine.py: error: {out} exists; remove it or give --out")
    fig, ax = plt.subplots(figsize=(10, 10 * (y1 - y0) / (xmax - xmin) + 1.2))
    coll = PolyCollection(polys, array=[s / scale for s in speed], cmap="viridis", edgecolors="0.3", linewidths=0.3)
    coll.set_clim(0, 1)
    ax.add_collection(coll)
    ax.quiver([c[0] * 1e3 for c in centres], [c[1] * 1e3 for c in centres], [w[0] for w in u], [w[1] for w in u],
              color="tab:red", width=0.0015)
    box_axes(ax, y0, y1, xmin, xmax)
    what = f"the walls' relative speed {scale:.3g} m/s" if a.wall_speed else f"the largest, {scale:.3g} m/s"
    ax.set_title(f"{os.path.basename(a.snapshot)}: non-affine speed over {what}; rms {rms:.3g} m/s "
                 f"({len(rings)} bubbles, {a.bins} bins)", fontsize=9)
    fig.colorbar(coll, ax=ax, shrink=0.7, label="non-affine speed (scaled)")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    print(f"nonaffine_speed (rms): {rms:.6g} m/s")
    print(f"figure: {out}")


if __name__ == "__main__":
    main()
