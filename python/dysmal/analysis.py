"""The analysis the studies use, written once (docs/python.md): pure Python, so the project's
scripts import it from the source tree (python/) as the package does.

    layering_contrast(fractions)   std / mean of a centroid histogram's bin fractions
    halves(samples), halves_drift  the halves test of a window's samples (8 blocks)
    block_standard_error(samples)  a window mean's standard error from 8 blocks
    ellipse_of(xs, ys)             a bubble outline's second-moment ellipse, as the engine's
    by_slope, by_order, transition, d_holds, interp_loglog, spread, alternation, MIN_RISE
                                   the flow curve's transition out of region D
    herschel_bulkley(rates, stresses), bootstrap(groups, fit)
                                   the slow flow's tau_y + K gamma^n, with intervals over
                                   resampled holds and trajectories (regions A and B)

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


# Regions A and B of the paper's flow curve (docs/study.md, "The lower decade"): the yield stress
# and the Herschel-Bulkley exponent of the slow flow, fitted to tau = tau_y + K gamma^n.

def herschel_bulkley(rates, stresses, n_range=(0.05, 3.0)):
    """The least-squares fit of tau = tau_y + K gamma^n to positive (rate, stress) points, in
    relative terms (each residual over its stress, so that a decade of stress weighs the same
    everywhere): a dict {tau_y, K, n, rms} with tau_y >= 0 and K > 0, rms the relative residuals'
    root mean square; None with fewer than 3 usable points. For each n the model is linear in
    (tau_y, K), solved exactly; n is found on a grid of 0.005 and refined by golden section. Where
    the best tau_y would be negative it is held at 0 (a power law)."""
    pts = [(g, t) for g, t in zip(rates, stresses) if g > 0 and t > 0]
    if len(pts) < 3:
        return None

    def solve(n):
        # minimise sum ((tau_y + K g^n - t) / t)^2: the normal equations of (tau_y, K)
        a11 = a12 = a22 = b1 = b2 = 0.0
        for g, t in pts:
            u, w = 1.0 / t, g ** n / t
            a11, a12, a22 = a11 + u * u, a12 + u * w, a22 + w * w
            b1, b2 = b1 + u, b2 + w
        det = a11 * a22 - a12 * a12
        ty, k = ((b1 * a22 - b2 * a12) / det, (a11 * b2 - a12 * b1) / det) if det > 0 else (-1.0, 0.0)
        if ty < 0 or k <= 0:  # a power law through the points (tau_y = 0)
            ty, k = 0.0, b2 / a22
        res = sum(((ty + k * g ** n - t) / t) ** 2 for g, t in pts)
        return res, ty, k

    lo, hi = n_range
    grid = [lo + 0.005 * i for i in range(int((hi - lo) / 0.005) + 1)]
    best = min(grid, key=lambda n: solve(n)[0])
    a, b = max(lo, best - 0.005), min(hi, best + 0.005)
    phi = (math.sqrt(5) - 1) / 2
    for _ in range(40):
        c, d = b - phi * (b - a), a + phi * (b - a)
        if solve(c)[0] < solve(d)[0]:
            b = d
        else:
            a = c
    n = (a + b) / 2
    res, ty, k = solve(n)
    return {"tau_y": ty, "K": k, "n": n, "rms": math.sqrt(res / len(pts))}


def bootstrap(groups, fit, draws=1000, seed=1):
    """Percentile intervals of a fit's parameters over resampled data: `groups` is a list of lists
    of points (one list per trajectory or run); each draw takes as many groups as there are, with
    replacement, and within each group as many of its points as it has, with replacement (holds
    and trajectories), and fits them with fit(points) -> dict or None. Returns {parameter: (the
    fit to all the data, 2.5 %, 97.5 %)} and how many draws gave a fit. Seeded: the same data give
    the same intervals."""
    import random
    rng = random.Random(seed)
    whole = fit([p for g in groups for p in g])
    if whole is None:
        return None, 0
    got = {k: [] for k in whole}
    for _ in range(draws):
        pick = [groups[rng.randrange(len(groups))] for _ in groups]
        pts = [g[rng.randrange(len(g))] for g in pick for _ in g]
        f = fit(pts)
        if f is not None:
            for k in got:
                got[k].append(f[k])
    ok = len(got[next(iter(got))])

    def pct(values, q):
        v = sorted(values)
        return v[min(len(v) - 1, max(0, int(round(q * (len(v) - 1)))))] if v else float("nan")
    return {k: (whole[k], pct(got[k], 0.025), pct(got[k], 0.975)) for k in whole}, ok


# The flow curve's four regions (the seed paper's A-D) placed on a study's summary by stated
# rules (docs/study.md, "The lower decade"; figures.py draws them on Fig. 2b):
#   C/D  the median over runs of the located transitions (transition() above);
#   A/B  per run, the largest rise of S as the rate falls between neighbouring holds at or below
#        `upper` (the paper's abrupt change of S at its A/B transition), from a hold that flows
#        (not a plug), where it exceeds MIN_RISE; the boundary is the faster hold of that pair
#        (the last one of B: the slower may be a plug, whose foam rate is not the rate its stress
#        belongs to); the median over those runs. (Rises only, and from a flowing hold, since
#        the lower decade's six runs: a plug's S falls as it relaxes, by 0.10 in run I, and run
#        VI's S falls smoothly, by at most 0.058 a step, with no jam: neither is an abrupt change
#        of the flow. The first version of the rule took the largest change either way.)
#   B/C  smooth in the paper, so no step locates it: it is where the two regimes' fits cross,
#        all runs together in the dimensionless form: the Herschel-Bulkley fit of A + B (the holds
#        at or below `upper`) and the straight line tau<d>/sigma = a + b Ca of C (the holds above
#        `upper` and below each run's transition; all of them where a run has none). Plugs are
#        left out of both fits.

PLUG = 0.01  # a plug: the bulk shears at less than this fraction of the walls' rate


def is_plug(r):
    """A solid sliding on its wall films (foam rate under PLUG of the wall rate): its stress is the
    films' friction, not the foam's flow, and its foam rate is not the rate that stress belongs to."""
    return not _f(r, "foam_shear_rate") > PLUG * _f(r, "wall_shear_rate")


def largest_order_change(rows, upper, rises_only=False):
    """The neighbouring holds (in wall-rate order, at or below `upper` 1/s) across which S changes
    most, either way (rises_only: most as a rise as the rate falls, from a hold that is not a
    plug): a dict with both wall rates, S at each, the change (slower minus faster) and the
    faster hold's row; None with fewer than two such holds (or no such rise)."""
    pts = sorted((r for r in rows if _f(r, "wall_shear_rate") <= upper * (1 + 1e-9)),
                 key=lambda r: -_f(r, "wall_shear_rate"))
    pairs = range(len(pts) - 1)
    if rises_only:
        pairs = [i for i in pairs if not is_plug(pts[i])
                 and _f(pts[i + 1], "nematic_order") > _f(pts[i], "nematic_order")]
    if not pairs:
        return None
    k = max(pairs, key=lambda i: abs(_f(pts[i + 1], "nematic_order") - _f(pts[i], "nematic_order")))
    hi, lo = pts[k], pts[k + 1]
    return {"wall_rate_above": _f(hi, "wall_shear_rate"), "wall_rate_below": _f(lo, "wall_shear_rate"),
            "order_above": _f(hi, "nematic_order"), "order_below": _f(lo, "nematic_order"),
            "change": _f(lo, "nematic_order") - _f(hi, "nematic_order"), "row": hi}


def _upward_crossings(f, lo, hi, points=400):
    """The x in [lo, hi] (a log grid, then bisection) where f goes from negative to positive."""
    xs = [lo * (hi / lo) ** (i / points) for i in range(points + 1)]
    out = []
    for a, b in zip(xs, xs[1:]):
        if f(a) < 0 <= f(b):
            for _ in range(60):
                m = math.sqrt(a * b)
                a, b = (m, b) if f(m) < 0 else (a, m)
            out.append(math.sqrt(a * b))
    return out


def _bc_fit(points):
    """B/C's rule on tagged points (Ca, tau<d>/sigma, True for A + B, False for C): {"ca": the
    Ca where A + B's fit rises above C's line, "ab_*" and "c_*" the fits' parameters}, or None
    where that does not happen exactly once over the points' range of Ca."""
    ab = [p for p in points if p[2]]
    c = [p for p in points if not p[2]]
    fit_ab = herschel_bulkley([p[0] for p in ab], [p[1] for p in ab])
    fit_c = herschel_bulkley([p[0] for p in c], [p[1] for p in c], n_range=(1.0, 1.0)) if len(c) >= 3 else None
    if not fit_ab or not fit_c:
        return None
    # Where the slow flow's curve rises above C's line as Ca grows: on either side of it the flow
    # curve follows the lower of the two (A + B below it, C above), as a smooth cross-over does.
    # (The two can cross again inside C, where the concave A + B curve, extrapolated, falls
    # below the line: that crossing goes the other way and is not counted.)
    lo, hi = min(p[0] for p in points), max(p[0] for p in points)
    xs = _upward_crossings(lambda x: fit_ab["tau_y"] + fit_ab["K"] * x ** fit_ab["n"]
                           - fit_c["tau_y"] - fit_c["K"] * x, lo, hi)
    if len(xs) != 1:
        return None
    return {"ca": xs[0], "ab_tau_y": fit_ab["tau_y"], "ab_K": fit_ab["K"], "ab_n": fit_ab["n"],
            "ab_rms": fit_ab["rms"], "c_a": fit_c["tau_y"], "c_b": fit_c["K"], "c_rms": fit_c["rms"]}


def regions(runs, transitions, upper=11.6, draws=1000):
    """The region boundaries of the rules above: {"CD": ..., "AB": ..., "BC": ...}, each (where the
    rule finds one) a dict with the median Ca ("capillary_number") and foam rate over the runs
    that have it and those runs' own values ("runs": {run: (foam rate, Ca)}). "BC" has its one
    Ca with a 95 % interval from a bootstrap over runs and holds ("interval", `draws` draws;
    "fit": the two fits' parameters) and each run's foam rate at that Ca. A boundary the rule does
    not find is absent. runs: {name: summary rows}; transitions: {name: transition(rows)} of the
    runs that have one (located over the holds above `upper`: below it a jam or a plug changes
    the slope and S more than region D's end does)."""
    out = {}
    if transitions:
        per = {n: (t["foam_shear_rate"], t["capillary_number"]) for n, t in transitions.items()}
        out["CD"] = {"foam_shear_rate": statistics.median(v[0] for v in per.values()),
                     "capillary_number": statistics.median(v[1] for v in per.values()), "runs": per}
    per = {}
    for name, rows in runs.items():
        c = largest_order_change(rows, upper, rises_only=True)
        if c and c["change"] > MIN_RISE:
            per[name] = (_f(c["row"], "foam_shear_rate"), _f(c["row"], "capillary_number"))
    if per:
        out["AB"] = {"foam_shear_rate": statistics.median(v[0] for v in per.values()),
                     "capillary_number": statistics.median(v[1] for v in per.values()), "runs": per}
    groups = []
    for name, rows in runs.items():
        t = transitions.get(name)
        pts = [(_f(r, "capillary_number"), _f(r, "stress_dimless"), _f(r, "wall_shear_rate") <= upper * (1 + 1e-9))
               for r in rows if not is_plug(r) and _f(r, "capillary_number") > 0 and _f(r, "stress_dimless") > 0
               and (t is None or _f(r, "wall_shear_rate") < t["wall_shear_rate"] * (1 - 1e-9))]
        if pts:
            groups.append(pts)
    ci, _ = bootstrap(groups, _bc_fit, draws=draws) if groups else (None, 0)
    if ci:
        ca = ci["ca"][0]
        rates = {}  # each run's foam rate at that Ca (Ca = mu gamma <d> / sigma: the ratio of its rows)
        for name, rows in runs.items():
            ratio = [_f(r, "foam_shear_rate") / _f(r, "capillary_number") for r in rows
                     if _f(r, "capillary_number") > 0 and _f(r, "foam_shear_rate") > 0]
            if ratio:
                rates[name] = (statistics.median(ratio) * ca, ca)
        out["BC"] = {"capillary_number": ca, "interval": ci["ca"][1:], "runs": rates,
                     "fit": {k: v[0] for k, v in ci.items() if k != "ca"},
                     "foam_shear_rate": statistics.median(v[0] for v in rates.values()) if rates else None}
    return out


# Region D over several trajectories of one material (docs/study.md, "What sets region D"): the
# holds in D of each trajectory, the pooled fit of D's branch, and the mean and spread of a
# located quantity over trajectories.

def d_region(rows, upper=11.6):
    """The holds in region D of one trajectory: those at and above the faster rate of the located
    transition's S pair (by_order's wall_rate_above, the point docs/study.md calls "last in D"),
    where transition() locates one over the holds above `upper`; [] where it does not."""
    holds = d_holds(rows, upper)
    if transition(holds) is None:
        return []
    top = by_order(holds)["wall_rate_above"]
    return [r for r in holds if _f(r, "wall_shear_rate") >= top * (1 - 1e-9)]


def _distinct_fit(points, least=3):
    """herschel_bulkley on (rate, stress) points, None with fewer than `least` distinct rates (a
    bootstrap draw of repeated points determines no curve)."""
    if len({p[0] for p in points}) < least:
        return None
    return herschel_bulkley([p[0] for p in points], [p[1] for p in points])


def d_branch(groups, draws=1000, seed=1):
    """The fit tau = a + b gamma^n (herschel_bulkley: a >= 0, relative residuals) to the holds in D
    of several trajectories of one material together: groups is one list of (foam rate, stress)
    per trajectory. Returns bootstrap's ({tau_y, K, n, rms: (fit, 2.5 %, 97.5 %)}, draws that gave
    a fit), resampling trajectories and their holds; (None, 0) with fewer than 3 distinct rates."""
    groups = [g for g in groups if g]
    if not groups or _distinct_fit([p for g in groups for p in g]) is None:
        return None, 0
    return bootstrap(groups, _distinct_fit, draws=draws, seed=seed)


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
