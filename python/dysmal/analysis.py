"""The analysis the studies use, written once (docs/python.md): pure Python, so the project's
scripts import it from the source tree (python/) as the package does.

    layering_contrast(fractions)   std / mean of a centroid histogram's bin fractions
    halves(samples), halves_drift  the halves test of a window's samples (8 blocks)
    block_standard_error(samples)  a window mean's standard error from 8 blocks
    ellipse_of(xs, ys)             a bubble outline's second-moment ellipse, as the engine's
    by_slope, by_order, transition, d_holds, interp_loglog, spread, alternation, MIN_RISE
                                   the flow curve's transition out of region D
    herschel_bulkley, bootstrap, is_plug, PLUG, largest_order_change, regions, d_region, d_branch
                                   the fits and the regions: in dysmal.fits, and by these names here

The ellipse (was scripts/shape.py):
The second-moment ellipse of a bubble's outline, as engine/Geometry.cc computes it (one fit
for every script: scripts/plot_shear.py and workflow/scripts/figures.py import it).

ellipse_of(xs, ys) -> ((cx, cy), a, b, theta): the centroid, the semi-axes a >= b of the ellipse
with the polygon's area and second moments of area, and the major axis's angle in (-pi/2, pi/2].
Moments are taken relative to the first node (as the engine does) so that positions far from the
origin keep their digits; ixx is the integral of x^2 about the centroid, iyy of y^2.

The transition locator (was workflow/scripts/flow_curve.py):
Locating the transition out of region D on a run's summary rows (one row per rate, the columns of
study_summary.csv), two ways that do not share data, for figures.py and compare.py:

  by_slope(rows)   on the flow curve (stress against foam shear rate, rates with a positive foam
                   rate only): between each pair of neighbouring segments, the change of the
                   log-log slope n = dln tau / dln gamma; the point shared by the pair across which
                   the curve flattens most as the rate rises (n above smaller than n below: the
                   seed's abrupt change of dtau/dgamma, with the drop in effective viscosity) is the
                   candidate. One rate step resolves it: a factor 1.26 at 10 rates per decade.
  by_order(rows)   on the nematic order: the neighbouring pair of rates across which S rises most
                   as the rate falls (the foam ordering into layers; below the transition S falls
                   with the rate, so this is the one rise). Its tau <d>/sigma is the pair's upper
                   point, the last one in region D.
  transition(rows) by_slope's point where it is one of by_order's pair (the two agree to one rate
                   step) and S rises there by more than MIN_RISE, else None: a run whose flow curve
                   and order do not change at the same step (the seed's run I in the top-decade
                   study, whose largest kink and largest rise of S lie a factor 4 apart in rate,
                   S staying 0.88-0.98 throughout) has no located transition.

MIN_RISE = 0.035 is measured, not derived: in the top-decade study (docs/study.md, 10 rates per
decade) the rises of S at the five located transitions are 0.041-0.093; the only other rises
above 0.03 are the next step of two of those transitions (IV 0.053, VI 0.041: S goes on rising
over two steps), and every rise away from a transition is at most 0.026 (run I as its foam slides
into a plug). In the reduced study (3 rates per decade, no region D) the rises of S are at most
0.023 except run I's 0.05 over 25 -> 11.6 1/s, a factor 2.15 in rate, where its flow curve has no
kink.
"""
import math
import statistics


def layering_contrast(fractions):
    """The layering contrast of a centroid histogram: the standard deviation of its bin fractions
    over their mean (0 for a uniform gap, about 0.7-0.9 in the seed's region D, 1.4-1.7 for the
    layered foam: docs/study.md); NaN for no bins or a zero mean."""
    fractions = list(fractions)
    if not fractions:
        return float("nan")
    m = statistics.mean(fractions)
    return statistics.pstdev(fractions) / m if m > 0 else float("nan")


def halves(samples):
    """|m2 - m1| / (s / sqrt(2)) of one window's samples cut into 8 blocks: m1, m2 the means of
    the first and last four blocks, s the blocks' standard deviation (about 1 or less for a
    steady window, docs/polydisperse.md "Holds"); 0 where the series is constant, None with
    fewer than 8 samples."""
    got = halves_drift(samples)
    return None if got is None else got[0]


def halves_drift(samples):
    """(the halves ratio, (m2 - m1) / mean of the blocks) of one window's samples, or None."""
    if len(samples) < 8:
        return None
    n = len(samples) // 8
    blocks = [statistics.mean(samples[k * n:(k + 1) * n]) for k in range(8)]
    d = statistics.mean(blocks[4:]) - statistics.mean(blocks[:4])
    err = statistics.stdev(blocks) / math.sqrt(2)
    m = statistics.mean(blocks)
    ratio = 0.0 if d == 0 else (abs(d) / err if err > 0 else float("inf"))
    return ratio, (d / m if m != 0 else float("nan"))


def block_standard_error(samples, blocks=8):
    """The standard error of a window's mean from `blocks` equal blocks of its samples (the
    blocks' standard deviation over sqrt(blocks)): blocks much longer than the correlation time
    are nearly independent, which single samples are not. None with fewer samples than blocks."""
    if len(samples) < blocks:
        return None
    n = len(samples) // blocks
    means = [statistics.mean(samples[k * n:(k + 1) * n]) for k in range(blocks)]
    return statistics.stdev(means) / math.sqrt(blocks)


def ellipse_of(xs, ys):
    n = len(xs)
    x0, y0 = xs[0], ys[0]
    a2 = sx = sy = sxx = syy = sxy = 0.0
    for k in range(n):
        px, py = xs[k] - x0, ys[k] - y0
        qx, qy = xs[(k + 1) % n] - x0, ys[(k + 1) % n] - y0
        c = px * qy - qx * py
        a2 += c
        sx += (px + qx) * c
        sy += (py + qy) * c
        sxx += (px * px + px * qx + qx * qx) * c
        syy += (py * py + py * qy + qy * qy) * c
        sxy += (px * qy + 2 * px * py + 2 * qx * qy + qx * py) * c
    area = a2 / 2
    cx, cy = sx / (3 * a2), sy / (3 * a2)
    ixx = sxx / 12 - area * cx * cx  # integral of x^2 about the centroid
    iyy = syy / 12 - area * cy * cy  # integral of y^2
    ixy = sxy / 24 - area * cx * cy
    mean, dev = (ixx + iyy) / 2, math.hypot((ixx - iyy) / 2, ixy)
    a = 2 * math.sqrt((mean + dev) / area)
    b = 2 * math.sqrt(max(mean - dev, 0.0) / area)
    return (cx + x0, cy + y0), a, b, 0.5 * math.atan2(2 * ixy, ixx - iyy)


MIN_RISE = 0.035  # see above: between the rises away from a transition (<= 0.026) and at one (>= 0.041)


def _f(r, k):
    return float(r[k])


def by_slope(rows):
    """The point of a run's flow curve where the log-log slope falls most as the rate rises: a dict
    with the foam and wall rates there, tau <d>/sigma, Ca, the slopes below and above, and the
    effective viscosity tau/gamma_foam at the neighbouring points; None with fewer than three
    usable points or where the slope never falls."""
    pts = sorted((_f(r, "foam_shear_rate"), _f(r, "shear_stress"), i) for i, r in enumerate(rows)
                 if _f(r, "foam_shear_rate") > 0 and _f(r, "shear_stress") > 0)
    if len(pts) < 3:
        return None
    slope = [(math.log(pts[k + 1][1]) - math.log(pts[k][1])) / (math.log(pts[k + 1][0]) - math.log(pts[k][0]))
             if pts[k + 1][0] != pts[k][0] else 0.0 for k in range(len(pts) - 1)]
    k = max(range(len(slope) - 1), key=lambda i: slope[i] - slope[i + 1])
    if not slope[k] - slope[k + 1] > 1e-9:  # (rounding of a straight stretch is not a fall)
        return None
    r = rows[pts[k + 1][2]]
    return {"foam_shear_rate": pts[k + 1][0], "wall_shear_rate": _f(r, "wall_shear_rate"),
            "stress_dimless": _f(r, "stress_dimless"), "capillary_number": _f(r, "capillary_number"),
            "slope_below": slope[k], "slope_above": slope[k + 1],
            "viscosity_below": pts[k][1] / pts[k][0], "viscosity_at": pts[k + 1][1] / pts[k + 1][0],
            "viscosity_above": pts[k + 2][1] / pts[k + 2][0]}


def by_order(rows):
    """The neighbouring pair of rates (in wall-rate order) across which S rises most as the rate
    falls: a dict with both wall rates, S at each, the rise, and tau <d>/sigma and Ca at the upper
    (faster) point; None when S never rises as the rate falls."""
    pts = sorted(rows, key=lambda r: -_f(r, "wall_shear_rate"))
    best = None
    for hi, lo in zip(pts, pts[1:]):
        rise = _f(lo, "nematic_order") - _f(hi, "nematic_order")
        if rise > 0 and (best is None or rise > best["rise"]):
            best = {"wall_rate_above": _f(hi, "wall_shear_rate"), "wall_rate_below": _f(lo, "wall_shear_rate"),
                    "order_above": _f(hi, "nematic_order"), "order_below": _f(lo, "nematic_order"), "rise": rise,
                    "stress_dimless": _f(hi, "stress_dimless"), "capillary_number": _f(hi, "capillary_number")}
    return best


def transition(rows, min_rise=MIN_RISE):
    """by_slope's point where by_order's pair contains its wall rate (the two locators agree to one
    rate step) and S rises there by more than min_rise, else None."""
    t, o = by_slope(rows), by_order(rows)
    if not t or not o or not o["rise"] > min_rise:
        return None
    w = t["wall_shear_rate"]
    close = [x for x in (o["wall_rate_above"], o["wall_rate_below"]) if abs(x - w) <= 1e-9 * max(abs(w), 1.0)]
    return t if close else None


def d_holds(rows, upper):
    """The holds where region D's end is looked for: those above `upper` 1/s (below it a jam or a
    plug changes the slope and S more than region D's end does)."""
    return [r for r in rows if _f(r, "wall_shear_rate") > upper * (1 + 1e-9)]


def interp_loglog(xs, ys, x):
    """ln-ln interpolation of y(x) through the points (sorted here); None outside their range or
    where a value is not positive."""
    pts = sorted((a, b) for a, b in zip(xs, ys) if a > 0 and b > 0)
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if x0 <= x <= x1 and x1 > x0:
            t = (math.log(x) - math.log(x0)) / (math.log(x1) - math.log(x0))
            return math.exp(math.log(y0) + t * (math.log(y1) - math.log(y0)))
    return None


def spread(runs, transitions, per_decade=4, grid=None):
    """The spread of tau <d>/sigma across runs at equal Ca, on a grid of `per_decade` points per
    decade (at the powers of ten and between), or at the Ca values of `grid`: rows
    (Ca, {run: value}, max/min - 1, where) for every Ca at least two runs cover, where `where` is
    "below" (under every covering run's transition Ca), "above" (over every one's) or "across"
    ("" without transitions). runs: {name: rows}; transitions: {name: by_slope(...)}."""
    if grid is None:
        cas = [_f(r, "capillary_number") for rs in runs.values() for r in rs if _f(r, "capillary_number") > 0]
        if not cas:
            return []
        lo, hi = min(cas), max(cas)
        k0, k1 = math.floor(math.log10(lo) * per_decade), math.floor(math.log10(hi) * per_decade)
        grid = [10 ** (k / per_decade) for k in range(k0, k1 + 2) if 10 ** (k / per_decade) <= hi]
    out = []
    for ca in grid:
        vals = {}
        for name, rs in runs.items():
            v = interp_loglog([_f(r, "capillary_number") for r in rs], [_f(r, "stress_dimless") for r in rs], ca)
            if v is not None:
                vals[name] = v
        if len(vals) < 2:
            continue
        cat = [transitions[n]["capillary_number"] for n in vals if transitions.get(n)]
        where = ("" if not cat else "below" if all(ca < c for c in cat) else
                 "above" if all(ca > c for c in cat) else "across")
        out.append((ca, vals, max(vals.values()) / min(vals.values()) - 1, where))
    return out


def alternation(velocities, skip=3):
    """The flow pattern of one velocity profile (a hold's binned mean vx, bins in order across the
    gap): the mean |dv_k - dv_(k+1)| of neighbouring bin-to-bin increments over their mean, the
    `skip` increments at each wall left out. 0 for a uniform shear (a straight profile); near 2
    (13/7 over the 13 increments of 20 bins) for a staircase of rows that each move as a whole and
    fill two bins (rows sliding over each other,
    the seed's layered flow with 20 bins across its 10 rows; a row spread over other numbers of
    bins gives less, so the bins should be about half a row wide). None where the profile does
    not increase on average."""
    d = [b - a for a, b in zip(velocities, velocities[1:])]
    d = d[skip:len(d) - skip] if skip else d
    if len(d) < 2:
        return None
    m = sum(d) / len(d)
    if not m > 0:
        return None
    return sum(abs(a - b) for a, b in zip(d, d[1:])) / (len(d) - 1) / m


def mean_spread(values):
    """(mean, sample standard deviation, standard error of the mean, count) of a list of numbers;
    the deviation and error are nan with fewer than two."""
    v = [float(x) for x in values]
    if not v:
        return float("nan"), float("nan"), float("nan"), 0
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, float("nan"), float("nan"), 1
    sd = statistics.stdev(v)
    return m, sd, sd / math.sqrt(len(v)), len(v)


def running_onset(samples, level=0.9, window=50, t_min=0.02):
    """The first time t >= t_min at which the mean of the next `window` samples of (t, value) falls
    below `level` (a foam falling into region D: S's 50-sample mean below 0.9, as
    scripts/d_onset.py); None if it never does."""
    s = [(t, v) for t, v in samples if t >= t_min]
    for i in range(len(s) - window + 1):
        if sum(v for _, v in s[i:i + window]) / window < level:
            return s[i][0]
    return None


# The fits and the regions live in dysmal.fits; their old names here still work
# (`from dysmal.analysis import regions`), loaded when first asked for, since fits uses this module.
_FITS = ("herschel_bulkley", "bootstrap", "PLUG", "is_plug", "largest_order_change", "regions", "d_region",
         "d_branch")


def __getattr__(name):
    if name in _FITS:
        from . import fits
        return getattr(fits, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
