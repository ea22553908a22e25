#!/usr/bin/python3
"""Region D's hysteresis loop (docs/study.md, "What sets region D"): a run swept up in rate and
down again (workflow/config/hysteresis.yaml), against a reference swept down only (the top
decade's run of the same foam). Prints Markdown, nothing fitted by hand:
  1. per wall rate: stress, tau<d>/sigma and S on the way up, on the way down and in the
     reference, and the up and down branches' stress difference;
  2. per branch: region D's edge as dysmal.analysis.transition locates it (the flow curve's
     largest fall of slope where S changes most between neighbouring rates, by more than
     MIN_RISE), over the branch's holds above --upper 1/s. On the way up the edge is where D
     begins, on the way down where it ends;
  3. the loop, from each branch's pair of holds across the edge (the locator's point is either
     hold of its pair): where D begins on the way up and ends on the way down, the rates that
     hold both branches (ordered up, in D down) with their tau<d>/sigma and S, and the loop's
     width in rate as the holds resolve it, at least and at most.
The up branch is the holds up to the fastest; the down branch is the fastest and those after
it. A run still under way gives the holds it has (its own summary.csv), and says what is
missing. With --figure, stress and S against the wall rate for the three branches.

  hysteresis.py [--run workflow/results/hysteresis:IV] [--reference workflow/results/top_decade:IV]
                [--upper 11.6] [--figure PNG]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python"))
from dysmal.analysis import MIN_RISE, _f, by_order, d_holds, transition  # noqa: E402
from dysmal.io import read_rows  # noqa: E402


def load(spec):
    results, run = spec.rsplit(":", 1)
    path = os.path.join(results, f"run_{run}", "summary.csv")
    if not os.path.exists(path):
        sys.exit(f"hysteresis.py: {path} does not exist")
    return read_rows(path)


def branches(rows):
    """(up, down): the holds up to the fastest, and the fastest with those after it."""
    if not rows:
        return [], []
    top = max(range(len(rows)), key=lambda i: _f(rows[i], "wall_shear_rate"))
    return rows[:top + 1], rows[top:]


def edge(rows, upper):
    """The transition over the holds above `upper`, or None; rows in any order."""
    holds = d_holds(rows, upper)
    return transition(holds) if len(holds) >= 3 else None


def loop(up, down):
    """The loop from each branch's pair of holds across D's edge (by_order: the neighbouring rates
    across which S changes most). The locator's point is either hold of its pair, so the edges are
    compared as pairs: D begins on the way up between the pair's rates, and ends on the way down
    between its pair's. Where the way up is still ordered and the way down still in D, both
    branches hold: those rates, and the loop's width as the holds resolve it (at least the span of
    those rates, at most the up pair's faster rate over the down pair's slower)."""
    u, d = by_order(up), by_order(down)
    first_d, last_ordered = u["wall_rate_above"], u["wall_rate_below"]
    last_d, first_ordered = d["wall_rate_above"], d["wall_rate_below"]
    key = lambda r: round(_f(r, "wall_shear_rate"), 6)  # noqa: E731
    downs = {key(r): r for r in down}
    both = [(r, downs[key(r)]) for r in up if key(r) in downs and _f(r, "wall_shear_rate") <= last_ordered * (1 + 1e-9)
            and _f(r, "wall_shear_rate") >= last_d * (1 - 1e-9) and _f(r, "wall_shear_rate") < first_d * (1 - 1e-9)
            and _f(r, "wall_shear_rate") > first_ordered * (1 + 1e-9)]
    text = (f"**The loop:** on the way up D begins between {last_ordered:.4g} and {first_d:.4g} 1/s; on the way "
            f"down it ends between {last_d:.4g} and {first_ordered:.4g} 1/s. ")
    if not both:
        return text + "No rate holds both branches: no loop resolved at these holds. One trajectory."
    rates = sorted(_f(r, "wall_shear_rate") for r, _ in both)
    pairs = "; ".join(f"{_f(x, 'wall_shear_rate'):.4g} 1/s: ordered up, tau<d>/sigma {_f(x, 'stress_dimless'):.3f}, "
                      f"S {_f(x, 'nematic_order'):.3f}; in D down, {_f(y, 'stress_dimless'):.3f}, S "
                      f"{_f(y, 'nematic_order'):.3f}" for x, y in sorted(both, key=lambda b: -_f(b[0], "wall_shear_rate")))
    least = (f"at least a factor {rates[-1] / rates[0]:.3g} in rate (those rates)" if len(rates) > 1
             else f"at least that rate")
    return (text + f"Both branches hold at {len(both)} rate{'s' if len(both) > 1 else ''} ({pairs}). The loop "
            f"spans {least} and at most a factor {first_d / first_ordered:.3g} ({first_d:.4g} over "
            f"{first_ordered:.4g} 1/s). One trajectory.")


def cell(r, k, fmt="{:.4g}"):
    return fmt.format(_f(r, k)) if r is not None else "-"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", default="workflow/results/hysteresis:IV")
    ap.add_argument("--reference", default="workflow/results/top_decade:IV")
    ap.add_argument("--upper", type=float, default=11.6)
    ap.add_argument("--figure")
    a = ap.parse_args()
    rows, ref = load(a.run), load(a.reference)
    # the reference's sweep down: its holds while the rate falls (a study may add holds after it)
    n = 1
    while n < len(ref) and _f(ref[n], "wall_shear_rate") < _f(ref[n - 1], "wall_shear_rate"):
        n += 1
    ref = ref[:n]
    up, down = branches(rows)
    turned = len(down) > 1
    key = lambda r: round(_f(r, "wall_shear_rate"), 6)  # noqa: E731
    by = {name: {key(r): r for r in b} for name, b in (("up", up), ("down", down if turned else []), ("ref", ref))}
    rates = sorted(set(by["up"]) | set(by["down"]) | {k for k in by["ref"] if k >= min(by["up"], default=0)},
                   reverse=True)
    print(f"## Hysteresis: {a.run} against {a.reference}\n")
    print(f"{len(up)} holds on the way up" + (f", {len(down) - 1} on the way down" if turned else
                                             ", none on the way down yet") + f" (of {len(rows)} written).\n")
    print("| wall rate (1/s) | up: stress (Pa) / tau<d>/sigma / S | down: stress / tau<d>/sigma / S "
          "| reference: stress / tau<d>/sigma / S | up - down stress |")
    print("|---|---|---|---|---|")
    for k in rates:
        u, d, r = by["up"].get(k), by["down"].get(k), by["ref"].get(k)
        diff = f"{100 * (_f(u, 'shear_stress') / _f(d, 'shear_stress') - 1):+.1f} %" if u and d else "-"
        print(f"| {k:.4g} | " + " | ".join(
            f"{cell(x, 'shear_stress')} / {cell(x, 'stress_dimless', '{:.3f}')} / {cell(x, 'nematic_order', '{:.3f}')}"
            for x in (u, d, r)) + f" | {diff} |")
    print(f"\n## Region D's edge (dysmal.analysis.transition over the holds above {a.upper:g} 1/s; "
          f"MIN_RISE {MIN_RISE})\n")
    print("| branch | located point: wall rate (1/s) | tau<d>/sigma | Ca | S across the edge (faster / slower hold) |")
    print("|---|---|---|---|---|")
    edges = {}
    for name, b in (("up (D begins)", up), ("down (D ends)", down if turned else []), ("reference (D ends)", ref)):
        e = edge(b, a.upper)
        edges[name.split()[0]] = e
        if e is None:
            why = "no holds yet" if not b else "none located"
            print(f"| {name} | {why} | | | |")
            continue
        o = by_order(d_holds(b, a.upper))
        print(f"| {name} | {e['wall_shear_rate']:.4g} | {e['stress_dimless']:.3f} | {e['capillary_number']:.4f} | "
              f"{o['order_above']:.3f} at {o['wall_rate_above']:.4g} / {o['order_below']:.3f} at "
              f"{o['wall_rate_below']:.4g} 1/s |")
    print()
    if edges.get("up") and edges.get("down"):
        print(loop(d_holds(up, a.upper), d_holds(down, a.upper)))
    else:
        print("**The loop:** not both edges located yet" + ("" if turned else " (the run has not turned)") + ".")
    if a.figure:
        draw(a.figure, up, down if turned else [], ref)


def draw(path, up, down, ref):
    draw_curves(path, [(rows, style, {"label": label}) for rows, label, style in
                       ((ref, "reference (down)", "k:o"), (up, "up", "C3-^"), (down, "down", "C0-v"))],
                figsize=(9, 3.6), legend_size=8)


def draw_curves(path, curves, figsize, legend_size):
    """Stress (log-log) and S (log rate) against the wall rate, side by side: one line per
    (rows, matplotlib format, keyword arguments) in `curves` (empty rows are left out)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=figsize)
    for rows, style, kw in curves:
        if not rows:
            continue
        w = [_f(r, "wall_shear_rate") for r in rows]
        ax.loglog(w, [_f(r, "shear_stress") for r in rows], style, ms=4, **kw)
        bx.semilogx(w, [_f(r, "nematic_order") for r in rows], style, ms=4, **kw)
    ax.set_xlabel("wall shear rate (1/s)"), ax.set_ylabel("wall stress (Pa)")
    bx.set_xlabel("wall shear rate (1/s)"), bx.set_ylabel("nematic order S")
    ax.legend(fontsize=legend_size)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"\nfigure: {path}")


if __name__ == "__main__":
    main()
