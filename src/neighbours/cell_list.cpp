#include <omp.h>

#include <cmath>
#include <numeric>

#include "crownsph/neighbours.hpp"

namespace crownsph {

void CellList::build(const double* x, const double* y, std::size_t n, const Box& box, double cell) {
  box_ = box;
  inv_cell_ = 1.0 / cell;
  nx_ = static_cast<long>(std::ceil((box.x_max - box.x_min) * inv_cell_)) + 1;
  ny_ = static_cast<long>(std::ceil((box.y_max - box.y_min) * inv_cell_)) + 1;
  const std::size_t n_cells = static_cast<std::size_t>(nx_ * ny_);
  constexpr std::uint32_t kOut = ~0u;
  cell_id_.resize(n);
  start_.assign(n_cells + 1, 0);
  outside_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(x[i] >= box.x_min && x[i] <= box.x_max && y[i] >= box.y_min && y[i] <= box.y_max)) {
      cell_id_[i] = kOut;
      ++outside_;  // also catches NaN
      continue;
    }
    const long a = cell_of(x[i], box.x_min), b = cell_of(y[i], box.y_min);
    cell_id_[i] = static_cast<std::uint32_t>(b * nx_ + a);
    ++start_[cell_id_[i] + 1];
  }
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
  sorted_.resize(n - outside_);
  xs_.resize(n - outside_);
  ys_.resize(n - outside_);
  // Fill cell by cell in index order: `start_[c]` is advanced as the cursor of cell c, then
  // restored by shifting (the cursor of c ends at the start of c + 1).
  for (std::size_t i = 0; i < n; ++i) {
    if (cell_id_[i] == kOut) continue;
    const std::uint32_t k = start_[cell_id_[i]]++;
    sorted_[k] = static_cast<std::uint32_t>(i);
    xs_[k] = x[i];
    ys_[k] = y[i];
  }
  for (std::size_t c = n_cells; c > 0; --c) start_[c] = start_[c - 1];
  start_[0] = 0;
}

void build_neighbours(const CellList& cells, const CubicSpline& kernel, const double* x,
                      const double* y, std::size_t n_targets, NeighbourList& out) {
  const double r2max = kernel.support() * kernel.support();
  const double* xs = cells.sorted_x();
  const double* ys = cells.sorted_y();
  // Count, then fill densely, each target gathering its own list in cell order: the lists do
  // not depend on the number of threads. Measured alternatives, both slower on 2 threads:
  // writing into per-thread buffers and copying (1.9x: the copy doubles the memory traffic
  // that limits this loop), and reserving each target's candidate count to skip the counting
  // pass (+15%: the gaps spoil the locality of every later pass).
  out.first.resize(n_targets);
  out.last.resize(n_targets);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_targets; ++i) {
    const double xi = x[i], yi = y[i];
    std::uint32_t c = 0;
    cells.for_each_candidate_range(xi, yi, [&](std::uint32_t k0, std::uint32_t k1) {
      for (std::uint32_t k = k0; k < k1; ++k) {
        const double dx = xi - xs[k], dy = yi - ys[k];
        c += (dx * dx + dy * dy < r2max);
      }
    });
    out.last[i] = c;
  }
  std::uint32_t total = 0;
  for (std::size_t i = 0; i < n_targets; ++i) {
    out.first[i] = total;
    total += out.last[i];
    out.last[i] = total;
  }
  out.n_pairs = total;
  if (out.j.size() < total) {  // grows only: no allocation once warm
    out.j.resize(total);
    out.w.resize(total);
    out.gx.resize(total);
    out.gy.resize(total);
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_targets; ++i) {
    const double xi = x[i], yi = y[i];
    std::uint32_t q = out.first[i];
    cells.for_each_candidate_range(xi, yi, [&](std::uint32_t k0, std::uint32_t k1) {
      for (std::uint32_t k = k0; k < k1; ++k) {
        const double dx = xi - xs[k], dy = yi - ys[k], r2 = dx * dx + dy * dy;
        if (r2 >= r2max) continue;
        double w, f;
        kernel.w_and_f(std::sqrt(r2), w, f);
        out.j[q] = cells.sorted(k);
        out.w[q] = w;
        out.gx[q] = f * dx;
        out.gy[q] = f * dy;
        ++q;
      }
    });
  }
}

}  // namespace crownsph
