// Verlet list of segment pairs over a cell list: see SegmentNeighbours.h.
#include "forces/SegmentNeighbours.h"

#include <algorithm>
#include <cmath>

#include "engine/ThreadPool.h"
#include "forces/FilmKernel.h"

namespace dysmal {

SegmentNeighbours::SegmentNeighbours(double cutoff, double skin, bool all_pairs, bool self_contact)
    : cutoff_(cutoff), skin_(all_pairs ? 0.0 : skin), all_pairs_(all_pairs),
      self_contact_(self_contact) {}

bool SegmentNeighbours::excluded(const State& s, int a, int b) const {
  const int ba = s.nodes.bubble[a], bb = s.nodes.bubble[b];
  if (ba != bb) return false;
  if (!self_contact_) return true;
  return next_[a] == b || next_[b] == a;  // neighbours along the ring share a node
}

std::size_t count_moved_nodes(const State& s, const double* ref_x, const double* ref_y,
                              std::size_t i0, std::size_t i1, double limit2) {
  const double* x = s.nodes.x.data();
  const double* y = s.nodes.y.data();
  // The vectorised count (forces/FilmKernel.h); on every step, so it matters.
  if (i1 <= i0 || count_moved(x + i0, y + i0, ref_x + i0, ref_y + i0, i1 - i0, limit2) == 0)
    return 0;
  // A bubble wrapped across the seam has moved by one period, not by its displacement.
  std::size_t moved = 0;
  for (std::size_t i = i0; i < i1; ++i) {
    const double dx = s.box.wrap_dx(x[i] - ref_x[i]), dy = y[i] - ref_y[i];
    moved += dx * dx + dy * dy > limit2;
  }
  return moved;
}

std::size_t SegmentNeighbours::moved_nodes(const State& s, std::size_t i0, std::size_t i1) const {
  if (ref_x_.size() != s.node_count()) return 0;
  return count_moved_nodes(s, ref_x_.data(), ref_y_.data(), i0, i1, 0.25 * skin_ * skin_);
}

bool SegmentNeighbours::needs_rebuild(const State& s, const bool* moved) const {
  if (all_pairs_ || topology_ != s.topology || ref_x_.size() != s.node_count()) return true;
  return moved ? *moved : moved_nodes(s, 0, s.node_count()) > 0;
}

bool SegmentNeighbours::update(const State& s, ThreadPool* pool, const bool* moved) {
  if (!needs_rebuild(s, moved)) return false;
  build(s, pool);
  return true;
}

void SegmentNeighbours::update_links(const State& s) {
  const std::size_t n = s.node_count();
  if (topology_ != s.topology || next_.size() != n) {
    next_.resize(n);
    for (std::size_t b = 0; b < s.bubble_count(); ++b) {
      const int first = s.bubbles.first[b], count = s.bubbles.count[b];
      for (int k = 0; k < count; ++k) next_[first + k] = first + (k + 1) % count;
    }
    topology_ = s.topology;
  }
}

void SegmentNeighbours::bin_segments(const State& s, double reach) {
  const std::size_t n = s.node_count();
  const auto& x = s.nodes.x;
  const auto& y = s.nodes.y;
  mid_x_.resize(n), mid_y_.resize(n), half_.resize(n);
  double max_len = 0, ylo = INFINITY, yhi = -INFINITY, xlo = INFINITY, xhi = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const int j = next_[i];
    double mx = 0.5 * (x[i] + x[j]);
    if (s.box.periodic_x) mx -= s.box.length_x * std::floor(mx / s.box.length_x);
    mid_x_[i] = mx;
    mid_y_[i] = 0.5 * (y[i] + y[j]);
    half_[i] = 0.5 * length(x[j] - x[i], y[j] - y[i]);
    max_len = std::max(max_len, 2 * half_[i]);
    ylo = std::min(ylo, mid_y_[i]), yhi = std::max(yhi, mid_y_[i]);
    xlo = std::min(xlo, mx), xhi = std::max(xhi, mx);
  }
  // Cells at least max_len + reach wide: partners of a segment lie in the 3x3 block around it.
  const double cell = max_len + reach;
  int nx, ny = std::max(1, static_cast<int>((yhi - ylo) / cell) + 1);
  double x0 = xlo, wx = cell;
  if (s.box.periodic_x) {
    nx = static_cast<int>(std::floor(s.box.length_x / cell));
    if (nx < 3 || all_pairs_) nx = 1;
    x0 = 0;
    wx = s.box.length_x / nx;
  } else {
    nx = std::max(1, static_cast<int>((xhi - xlo) / cell) + 1);
  }
  if (all_pairs_) ny = 1, nx = 1;
  const int cells = nx * ny;
  cell_of_.resize(n);
  cell_start_.assign(cells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int cx = std::min(nx - 1, static_cast<int>((mid_x_[i] - x0) / wx));
    const int cy = std::min(ny - 1, static_cast<int>((mid_y_[i] - ylo) / cell));
    cell_of_[i] = cy * nx + cx;
    ++cell_start_[cell_of_[i] + 1];
  }
  for (int c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_items_[fill_[cell_of_[i]]++] = static_cast<int>(i);
  cell_blocks(s, nx, ny);
}

// The 3x3 block of each cell (fewer, without repeats, when the period has under 3 columns).
void SegmentNeighbours::cell_blocks(const State& s, int nx, int ny) {
  block_.assign(std::size_t(nx * ny) * 10, -1);
  for (int cy = 0; cy < ny; ++cy)
    for (int cx = 0; cx < nx; ++cx) {
      int* list = &block_[std::size_t(cy * nx + cx) * 10];
      int count = 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int ny2 = cy + dy;
          int nx2 = cx + dx;
          if (ny2 < 0 || ny2 >= ny) continue;
          if (s.box.periodic_x) nx2 = (nx2 + nx) % nx;
          else if (nx2 < 0 || nx2 >= nx) continue;
          const int c2 = ny2 * nx + nx2;
          if (std::find(list, list + count, c2) == list + count) list[count++] = c2;
        }
    }
}

void SegmentNeighbours::find_pairs(const State& s, double reach, int t, int threads) {
  const auto& x = s.nodes.x;
  const auto& y = s.nodes.y;
  auto& out = per_thread_[t];
  out.clear();
  std::vector<int>& partners = partners_[t];
  const auto [a0, a1] = ThreadPool::block(s.node_count(), t, threads);
  for (std::size_t ua = a0; ua < a1; ++ua) {
    const int a = static_cast<int>(ua);
    partners.clear();
    const int* list = &block_[std::size_t(cell_of_[a]) * 10];
    for (int k = 0; k < 9 && list[k] >= 0; ++k)
      for (int ib = cell_start_[list[k]]; ib < cell_start_[list[k] + 1]; ++ib) {
        const int b = cell_items_[ib];
        if (b <= a || excluded(s, a, b)) continue;
        const double ddx = s.box.wrap_dx(mid_x_[b] - mid_x_[a]), ddy = mid_y_[b] - mid_y_[a];
        const double bound = half_[a] + half_[b] + reach;
        if (ddx * ddx + ddy * ddy > bound * bound) continue;
        // Bounding boxes (b moved to a's periodic image) closer than reach: the gap between
        // boxes never exceeds the distance, so this keeps every pair within reach.
        const double shift = s.box.wrap_dx(x[b] - x[a]) - (x[b] - x[a]);
        const int an = next_[a], bn = next_[b];
        const double bx0 = x[b] + shift, bx1 = x[bn] + shift;
        if (std::min(bx0, bx1) - std::max(x[a], x[an]) >= reach ||
            std::min(x[a], x[an]) - std::max(bx0, bx1) >= reach ||
            std::min(y[b], y[bn]) - std::max(y[a], y[an]) >= reach ||
            std::min(y[a], y[an]) - std::max(y[b], y[bn]) >= reach)
          continue;
        partners.push_back(b);
      }
    std::sort(partners.begin(), partners.end());
    for (int b : partners) out.push_back({a, b});
  }
}

void SegmentNeighbours::build(const State& s, ThreadPool* pool) {
  const double reach = cutoff_ + skin_;
  update_links(s);
  bin_segments(s, reach);
  // Pairs (a, b > a) by blocks of a, one block per thread; each a's partners sorted. The
  // concatenation in thread order is the one canonical order (a, then b) whatever the thread
  // count, so the force sums do not depend on how the list was found.
  const int threads = pool ? pool->size() : 1;
  per_thread_.resize(threads);
  partners_.resize(threads);
  auto work = [&](int t) { find_pairs(s, reach, t, threads); };
  if (pool) pool->run(work);
  else work(0);
  pairs_.clear();
  for (const auto& part : per_thread_) pairs_.insert(pairs_.end(), part.begin(), part.end());
  ref_x_ = s.nodes.x;
  ref_y_ = s.nodes.y;
  ++rebuilds_;
}

}  // namespace dysmal
