#!/usr/bin/python3
"""workflow/scripts/flow_curve.py on made-up summary rows whose answers are known by construction:
  - a flow curve tau = gamma^(1/2) up to gamma_t = 40 1/s and tau = 40^(1/2) (flat) above, on
    rates 10 per decade: the log-log slope goes 0.5 -> 0.5 -> 0 -> 0, so by_slope must return the
    shared point at gamma_t, slopes 0.5 below and 0 above (to rounding, 1e-9);
  - an order S that falls as the rate falls (0.02 per step) except one rise of 0.09 between the
    wall rates 58 and 46 1/s, and a smaller one of 0.05 elsewhere: by_order must return the
    larger, with the faster rate's tau<d>/sigma;
  - two runs with the same tau<d>/sigma(Ca) = Ca^0.3 below Ca = 0.02 and one 10 % higher above
    (ln-ln interpolation is exact for a power law): the spread must be 0 (to 1e-9) at every Ca up
    to the last point under both transitions, and 10 % from the first point over them;
  - the regions' rules (dysmal.analysis.regions) on two runs of 21 rates made from known curves
    in the dimensionless form, Ca = 2e-4 x the foam rate (half the wall rate): A + B (wall rates
    up to 11.6 1/s) 0.05 + 2 Ca^0.5, C 0.099443 + 20 Ca, flat above a transition at 46.2 1/s
    where S rises by 0.09; S jumping by 0.1 between 3.67 and 2.91 1/s in one run and 2.91 and
    2.31 in the other; one plug (foam rate 1e-3 of the wall's) at 1.16 1/s that fits to either
    side would pull off their curves. The line is drawn through the curve at Ca = 0.002, where
    the curve rises above it (the smaller root of 20 x - 2 sqrt(x) + 0.049443 = 0; the other,
    0.003056, is the downward crossing); the A/B boundary is the faster hold of each jump, the median of the two;
    C/D the transition's point. Tolerance 1e-4 relative: exact data, so the fits recover the
    curves to the golden-section search's resolution in n (far below that);
  - region D over trajectories (dysmal.analysis.d_region, d_branch): three made-up trajectories
    on the region-D study's 7 rates (foam rate = wall rate), each on the branch tau = 2 + 0.001
    gamma^2 (Pa) from its own last hold in D upwards (58.1, 73.2 and 92.1 1/s) and on
    tau = c gamma^0.7 below, c set so that the stress rises by a tenth across the step (so the
    slope falls there and S rises by 0.09): d_region must return exactly the holds of the
    branch, and d_branch's pooled fit recover a = 2, b = 0.001, n = 2 (exact data: 1e-4
    relative, the golden-section search's resolution in n is far finer), its intervals holding
    them; a trajectory whose S never rises has no region D;
  - mean_spread on 1, 2, 3: mean 2, deviation 1, error 1/sqrt(3); running_onset on S = 0.97 up
    to t = 0.5 s and 0.86 after, 1-ms samples: the first 50-sample window whose mean is under
    0.9 holds 32 samples after 0.5 s (31 give 0.9018, 32 give 0.8996), so it starts at 0.482 s;
  - the flow pattern's alternation index on 20 bins (19 increments, 3 left out at each wall: 13):
    0 for a straight profile; for a staircase of rows two bins wide the 13 increments alternate
    1, 0, ..., 1 (mean 7/13) and every neighbouring difference is 1, so 13/7 = 1.857 (2 in the
    limit of many rows); None for a flat profile.
  flow_curve_check.py"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "workflow", "scripts"))
from flow_curve import alternation, by_order, by_slope, spread, transition  # noqa: E402
from dysmal.analysis import d_branch, d_region, mean_spread, regions, running_onset  # noqa: E402
# (flow_curve puts python/ on the path)


def row(wall, foam, tau, s=0.9, dimless=None, ca=None):
    return {"wall_shear_rate": str(wall), "foam_shear_rate": str(foam), "shear_stress": str(tau),
            "nematic_order": str(s), "stress_dimless": str(dimless if dimless is not None else tau / 10),
            "capillary_number": str(ca if ca is not None else foam * 1e-4)}


def check(ok, what):
    if not ok:
        print("FAIL:", what)
        sys.exit(1)
    print("ok:", what)


def main():
    rates = [100 * 10 ** (-k / 10) for k in range(12)] + [40.0]
    rates = sorted(set(round(r, 9) for r in rates), reverse=True)
    rows = [row(g, g, math.sqrt(min(g, 40.0))) for g in rates]
    t = by_slope(rows)
    check(t is not None and abs(t["foam_shear_rate"] - 40.0) < 1e-9, f"by_slope finds the kink at 40 1/s ({t and t['foam_shear_rate']})")
    check(abs(t["slope_below"] - 0.5) < 1e-9 and abs(t["slope_above"]) < 1e-9,
          f"slopes 0.5 below and 0 above ({t['slope_below']}, {t['slope_above']})")
    # the effective viscosity tau/gamma at the neighbouring points, by hand
    below = [g for g in rates if g < 40][0]
    check(abs(t["viscosity_below"] - math.sqrt(below) / below) < 1e-12, "effective viscosity below the kink")

    walls = [116, 92, 73, 58, 46, 37, 29, 23]
    s = [0.80, 0.78, 0.83, 0.81, 0.90, 0.88, 0.86, 0.84]  # rises: 92->73 by 0.05, 58->46 by 0.09
    rows = [row(w, w, 1.0, s=sv, dimless=0.01 * w) for w, sv in zip(walls, s)]
    o = by_order(rows)
    check(o["wall_rate_above"] == 58 and o["wall_rate_below"] == 46 and abs(o["rise"] - 0.09) < 1e-12,
          f"by_order finds the larger rise, 58 -> 46 1/s ({o['wall_rate_above']} -> {o['wall_rate_below']})")
    check(abs(o["stress_dimless"] - 0.58) < 1e-12, "by_order's tau<d>/sigma is the faster rate's")
    check(by_order([row(w, w, 1.0, s=0.9 - 0.01 * k) for k, w in enumerate(walls)]) is None,
          "no rise, no transition by order")

    cas = [1e-4 * 10 ** (k / 5) for k in range(16)]  # 1e-4 .. 1e-1
    a = [row(1, 1, 1, dimless=c ** 0.3, ca=c) for c in cas]
    b = [row(1, 1, 1, dimless=c ** 0.3 * (1.1 if c > 0.02 else 1.0), ca=c) for c in cas]
    trans = {"a": {"capillary_number": 0.02}, "b": {"capillary_number": 0.02}}
    rows = spread({"a": a, "b": b}, trans)
    # below, up to the last point under 0.02 (the segment across 0.02 interpolates the step)
    last_below = max(c for c in cas if c < 0.02)
    below = [sp for ca, _, sp, where in rows if where == "below" and ca <= last_below]
    above = [(ca, sp) for ca, _, sp, where in rows if where == "above"]
    check(below and max(below) < 1e-9, f"no spread below the transitions ({len(below)} points)")
    # above, both runs' points lie beyond the first point past 0.02: there b = 1.1 a exactly
    first_above = min(c for c in cas if c > 0.02)
    exact = [sp for ca, sp in above if ca >= first_above]
    check(exact and all(abs(sp - 0.1) < 1e-9 for sp in exact), f"10 % above the transitions ({len(exact)} points)")

    # the locators together: a flow curve that steepens as the rate rises (n = 0.2 then 1 above
    # 40 1/s: no flattening) has no by_slope point; a kink and a rise of S at the same step agree;
    # a kink at 40 1/s with S rising at another step (58 -> 46) is not a transition
    steep = [row(g, g, g ** 0.2 if g <= 40 else 40 ** 0.2 * (g / 40)) for g in rates]
    check(by_slope(steep) is None, "no flattening, no by_slope point")
    walls = [100 * 10 ** (-k / 10) for k in range(12)]
    kink = 100 * 10 ** (-4 / 10)  # 39.8 1/s, a wall rate of the list
    order_at = lambda w: 0.82 if w > kink * 1.01 else 0.95 - 0.001 * (kink - w)  # rises across kink
    rows = [row(w, w, math.sqrt(min(w, kink)), s=order_at(w)) for w in walls]
    t = transition(rows)
    check(t is not None and abs(t["wall_shear_rate"] - kink) < 1e-9, f"kink and rise of S at one step agree ({t and t['wall_shear_rate']})")
    s_else = [0.9 - 0.01 * k + (0.1 if k == 8 else 0.0) for k in range(12)]  # the rise at 25.1 -> 20 1/s
    rows = [row(w, w, math.sqrt(min(w, kink)), s=sv) for w, sv in zip(walls, s_else)]
    check(by_slope(rows) is not None and by_order(rows) is not None and transition(rows) is None,
          "a kink and a rise of S at different steps: no transition")
    # the same kink with S rising there by 0.03 only (MIN_RISE 0.035): not a transition; by 0.04: one
    for rise, want in ((0.03, False), (0.04, True)):
        sv = [0.9 - 0.001 * k + (rise if walls[k] <= kink * 1.000001 else 0.0) for k in range(12)]
        rows = [row(w, w, math.sqrt(min(w, kink)), s=x) for w, x in zip(walls, sv)]
        check((transition(rows) is not None) == want, f"a rise of S of {rise} at the kink: transition {want}")

    # the regions' rules on made-up 21-rate runs (the docstring's numbers)
    walls = [116 * 10 ** (-k / 10) for k in range(21)]
    walls[-1] = 1.16
    line_a = 0.05 + 2 * math.sqrt(0.002) - 20 * 0.002  # the line through the A + B curve at 0.002
    made = {}
    for name, jump_at in (("x", 3.6682420857953204), ("y", 2.913788260551113)):
        rs = []
        for w in walls:
            g = w / 2
            ca = 2e-4 * g
            if w <= 11.6 * (1 + 1e-9):
                tau = 0.05 + 2 * math.sqrt(ca)
            elif w < 46.18:
                tau = line_a + 20 * ca
            else:
                tau = line_a + 20 * 2e-4 * 46.18043178 / 2
            sv = 0.80 if w > 46.19 else (0.89 - 0.001 * (46.2 - w) if w > 11.7 else 0.85 - 0.005 * (11.6 - w))
            if w < jump_at * 0.999:
                sv += 0.1
            rs.append(row(w, g, tau * 10, s=sv, dimless=tau, ca=ca))
        made[name] = rs
    plug = row(1.16, 1.16e-3, 5.0, s=0.95, dimless=0.5, ca=2e-4 * 1.16e-3)
    made["x"][-1] = plug
    trans = {n: t for n, t in ((n, transition([r for r in rs if float(r["wall_shear_rate"]) > 11.6 * (1 + 1e-9)]))
                               for n, rs in made.items()) if t}
    check(sorted(trans) == ["x", "y"] and all(abs(t["wall_shear_rate"] - 46.18) < 0.01 for t in trans.values()),
          f"both made runs' transitions at 46.2 1/s ({[t['wall_shear_rate'] for t in trans.values()]})")
    b = regions(made, trans, 11.6, draws=50)
    root = ((2 - math.sqrt(4 - 80 * (line_a - 0.05))) / 40) ** 2  # the upward crossing, by hand
    check(abs(root - 0.002) < 1e-12, f"the upward crossing by hand is 0.002 ({root:.7f})")
    check("BC" in b and abs(b["BC"]["capillary_number"] / root - 1) < 1e-4,
          f"B/C at the curves' upward crossing {root:.6g} ({b.get('BC', {}).get('capillary_number')})")
    lo, hi = b["BC"]["interval"]
    check(lo <= root * (1 + 1e-4) and hi >= root * (1 - 1e-4), f"B/C's interval [{lo:.6g}, {hi:.6g}] holds it")
    ab_x = 2e-4 * 3.6682420857953204 / 2
    ab_y = 2e-4 * 2.913788260551113 / 2
    check("AB" in b and abs(b["AB"]["capillary_number"] - 0.5 * (ab_x + ab_y)) < 1e-12,
          f"A/B at the median of the jumps' faster holds ({b.get('AB', {}).get('capillary_number')})")
    check("CD" in b and abs(b["CD"]["capillary_number"] - 2e-4 * 46.18043178 / 2) < 1e-9, "C/D at the transition")

    rates = [116.0, 92.14207522801665, 73.19105195970242, 58.13771910076358, 46.18043178420567,
             36.682420857953204, 29.13788260551113]
    groups, found = [], []
    for last in (3, 2, 1):  # the index in `rates` of the trajectory's last hold in D
        d_law = [2 + 0.001 * g ** 2 for g in rates[:last + 1]]
        c = 1.1 * d_law[-1] / rates[last + 1] ** 0.7
        taus = d_law + [c * g ** 0.7 for g in rates[last + 1:]]
        orders = [0.80] * (last + 1) + [0.89 + 0.001 * k for k in range(len(rates) - last - 1)]
        rs = [row(g, g, t, s=o) for g, t, o in zip(rates, taus, orders)]
        d = d_region(rs, upper=11.6)
        found.append(sorted(float(r["wall_shear_rate"]) for r in d) == sorted(rates[:last + 1]))
        groups.append([(float(r["foam_shear_rate"]), float(r["shear_stress"])) for r in d])
    check(all(found), f"d_region returns each made trajectory's branch ({[len(g) for g in groups]} holds)")
    ci, ok = d_branch(groups, draws=50)
    truth = {"tau_y": 2.0, "K": 0.001, "n": 2.0}
    check(ci is not None and all(abs(ci[k][0] / v - 1) < 1e-4 for k, v in truth.items()),
          f"d_branch recovers a = 2, b = 0.001, n = 2 ({ci and {k: ci[k][0] for k in truth}})")
    check(ok > 0 and all(ci[k][1] <= v * (1 + 1e-4) and ci[k][2] >= v * (1 - 1e-4) for k, v in truth.items()),
          f"d_branch's intervals hold them ({ok} draws)")
    flat = [row(g, g, g ** 0.5, s=0.9 - 0.01 * k) for k, g in enumerate(rates)]
    check(d_region(flat, upper=11.6) == [], "no region D where S never rises")
    m, sd, se, n = mean_spread([1, 2, 3])
    check((m, sd, n) == (2.0, 1.0, 3) and abs(se - 1 / math.sqrt(3)) < 1e-15, "mean_spread of 1, 2, 3")
    samples = [(k * 0.001, 0.97 if k < 500 else 0.86) for k in range(1000)]
    on = running_onset(samples)
    check(on is not None and abs(on - 0.482) < 1e-12, f"running_onset at 0.482 s ({on})")
    check(running_onset([(k * 0.001, 0.95) for k in range(1000)]) is None, "no onset where S stays above 0.9")

    straight = [0.1 * k for k in range(20)]
    check(abs(alternation(straight)) < 1e-9, "alternation 0 for a uniform shear")
    stairs = [float(k // 2) for k in range(20)]
    check(abs(alternation(stairs) - 13 / 7) < 1e-12, f"alternation 13/7 for rows two bins wide ({alternation(stairs)})")
    check(alternation([1.0] * 20) is None, "no alternation for a profile that does not increase")


if __name__ == "__main__":
    main()
