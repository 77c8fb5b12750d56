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
  cell_id_.assign(n, kOut);
  start_.assign(n_cells + 1, 0);
  outside_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(x[i] >= box.x_min && x[i] <= box.x_max && y[i] >= box.y_min && y[i] <= box.y_max)) {
      ++outside_;  // also catches NaN
      continue;
    }
    const long a = cell_of(x[i], box.x_min), b = cell_of(y[i], box.y_min);
    cell_id_[i] = static_cast<std::uint32_t>(b * nx_ + a);
    ++start_[cell_id_[i] + 1];
  }
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
  sorted_.resize(n - outside_);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    if (cell_id_[i] != kOut) sorted_[fill[cell_id_[i]]++] = static_cast<std::uint32_t>(i);
}

void build_neighbours(const CellList& cells, const CubicSpline& kernel, const double* x,
                      const double* y, std::size_t n_targets, NeighbourList& out) {
  const double r2max = kernel.support() * kernel.support();
  out.offset.assign(n_targets + 1, 0);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_targets; ++i) {
    std::uint32_t c = 0;
    cells.for_each_candidate(x[i], y[i], [&](std::uint32_t j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      c += (dx * dx + dy * dy < r2max);
    });
    out.offset[i + 1] = c;
  }
  std::partial_sum(out.offset.begin(), out.offset.end(), out.offset.begin());
  const std::size_t m = out.offset[n_targets];
  out.j.resize(m);
  out.w.resize(m);
  out.gx.resize(m);
  out.gy.resize(m);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_targets; ++i) {
    std::uint32_t k = out.offset[i];
    cells.for_each_candidate(x[i], y[i], [&](std::uint32_t j) {
      const double dx = x[i] - x[j], dy = y[i] - y[j], r2 = dx * dx + dy * dy;
      if (r2 >= r2max) return;
      const double r = std::sqrt(r2), f = kernel.f(r);
      out.j[k] = j;
      out.w[k] = kernel.w(r);
      out.gx[k] = f * dx;
      out.gy[k] = f * dy;
      ++k;
    });
  }
}

}  // namespace crownsph
