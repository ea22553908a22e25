"""The fits of the studies' flow curves (docs/python.md), split from dysmal.analysis, which they
build on (its transition locator, its reading of rows) and which still gives them by their old
names:

    herschel_bulkley(rates, stresses), bootstrap(groups, fit)
                                   the slow flow's tau_y + K gamma^n, with intervals over
                                   resampled holds and trajectories (regions A and B)
    is_plug, PLUG, largest_order_change, regions
                                   the paper's regions A-D placed by stated rules
    d_region, d_branch             region D over trajectories: its holds and its branch's fit
"""
import math
import statistics

from .analysis import MIN_RISE, _f, by_order, d_holds, transition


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
