"""The second-moment ellipse of a bubble's outline, as engine/Geometry.cc computes it (one fit
for every script: scripts/plot_shear.py and workflow/scripts/figures.py import it).

ellipse_of(xs, ys) -> ((cx, cy), a, b, theta): the centroid, the semi-axes a >= b of the ellipse
with the polygon's area and second moments of area, and the major axis's angle in (-pi/2, pi/2].
Moments are taken relative to the first node (as the engine does) so that positions far from the
origin keep their digits; ixx is the integral of x^2 about the centroid, iyy of y^2.
"""
import math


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
