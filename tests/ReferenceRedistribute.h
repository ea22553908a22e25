// The scalar redistribution loop of poststep/Redistribute.cc as it stood before the vectorised
// passes (poststep/RedistributeKernel.cc) replaced it (commit 770c258, less the force-work term
// of its power): the reference the kernel must match bit for bit.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/State.h"

namespace dysmal::testing {

struct ReferenceRedistribute {
  struct Scratch {
    std::vector<double> len, move, nx, ny, nvx, nvy, nw;
    double added = 0;
  };
  double max_step_ = 1e-7;
  double bubble(State& s, int b, double fraction, Scratch& w) const {
    auto& n = s.nodes;
    const int first = s.bubbles.first[b], count = s.bubbles.count[b];
    w.len.resize(count), w.move.resize(count);
    w.nx.resize(count), w.ny.resize(count), w.nvx.resize(count), w.nvy.resize(count),
        w.nw.resize(count);
    double perimeter = 0;
    for (int k = 0; k < count; ++k) {
      const int i = first + k, j = k + 1 == count ? first : i + 1;
      w.len[k] = length(n.x[j] - n.x[i], n.y[j] - n.y[i]);
      perimeter += w.len[k];
    }
    // Offsets from equal spacing that keep the mean arc-length position: s_k - k P/N has mean d,
    // the target of node k is d + k P / N.
    const double spacing = perimeter / count;
    double arc = 0, mean = 0;
    for (int k = 0; k < count; ++k) {
      w.move[k] = arc - k * spacing;  // s_k - k P/N for now
      mean += w.move[k];
      arc += w.len[k];
    }
    mean /= count;
    for (int k = 0; k < count; ++k) {
      const int kp = k == 0 ? count - 1 : k - 1;
      const double d = fraction * (mean - w.move[k]);
      // At most a quarter of the segment the node moves into: a node next to a collapsed segment
      // stays free to move away from it (a limit by the shorter of its two segments trapped it).
      const double limit = std::min(max_step_, 0.25 * (d > 0 ? w.len[k] : w.len[kp]));
      w.move[k] = std::clamp(d, -limit, limit);
    }
    double added = 0;
    for (int k = 0; k < count; ++k) {
      const int kp = k == 0 ? count - 1 : k - 1, kn = k + 1 == count ? 0 : k + 1;
      const int i = first + k, ip = first + kp, in = first + kn;
      const double d = w.move[k];
      w.nw[k] = n.segment_weight[i];
      if (d == 0) {
        w.nx[k] = n.x[i], w.ny[k] = n.y[i], w.nvx[k] = n.vx[i], w.nvy[k] = n.vy[i];
        continue;
      }
      // The circle through the neighbours: tangent ~ a/|a| |b| + b/|b| |a|, curvature
      // 2 (a x b) / (|a| |b| |a + b|); the node moves by arc length d along it (second order).
      const double ax = n.x[i] - n.x[ip], ay = n.y[i] - n.y[ip], bx = n.x[in] - n.x[i],
                   by = n.y[in] - n.y[i];
      const double la = w.len[kp], lb = w.len[k];
      double tx = ax / la * lb + bx / lb * la, ty = ay / la * lb + by / lb * la;
      const double tl = length(tx, ty);
      tx /= tl, ty /= tl;
      const double kappa = 2 * (ax * by - ay * bx) / (la * lb * length(ax + bx, ay + by));
      w.nx[k] = n.x[i] + d * tx - 0.5 * d * d * kappa * ty;
      w.ny[k] = n.y[i] + d * ty + 0.5 * d * d * kappa * tx;
      // Velocity interpolated along the segment the node moves into.
      const int toward = d > 0 ? in : ip;
      const double f = std::abs(d) / (d > 0 ? lb : la);
      w.nvx[k] = n.vx[i] + f * (n.vx[toward] - n.vx[i]);
      w.nvy[k] = n.vy[i] + f * (n.vy[toward] - n.vy[i]);
      added += 0.5 * n.mass[i] *
               (w.nvx[k] * w.nvx[k] + w.nvy[k] * w.nvy[k] - n.vx[i] * n.vx[i] - n.vy[i] * n.vy[i]);
    }
    // Material hand-over (from the old weights): a node moving forward by d passes over d / l_k
    // of segment k, which now lies behind it in segment k - 1; backward, the reverse.
    for (int k = 0; k < count; ++k) {
      const double d = w.move[k];
      if (d == 0) continue;
      const int kp = k == 0 ? count - 1 : k - 1;
      if (d > 0) {
        const double amount = n.segment_weight[first + k] * d / w.len[k];
        w.nw[k] -= amount, w.nw[kp] += amount;
      } else {
        const double amount = n.segment_weight[first + kp] * -d / w.len[kp];
        w.nw[kp] -= amount, w.nw[k] += amount;
      }
    }
    for (int k = 0; k < count; ++k) {
      const int i = first + k;
      n.x[i] = w.nx[k], n.y[i] = w.ny[k], n.vx[i] = w.nvx[k], n.vy[i] = w.nvy[k];
      n.segment_weight[i] = w.nw[k];
    }
    return added;
  }
};

}  // namespace dysmal::testing
