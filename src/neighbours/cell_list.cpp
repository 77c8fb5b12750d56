#include <omp.h>

#include <cmath>
#include <numeric>
#include <utility>

#include "crownsph/neighbours.hpp"

namespace crownsph {

void CellList::build(const double* x, const double* y, std::size_t n, const Box& box, double reach,
                     int split) {
  box_ = box;
  split_ = split;
  inv_cell_ = split / reach;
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

// A fresh search: candidate lists with no skin, filtered at once.
void build_neighbours(const CellList& cells, const CubicSpline& kernel, const double* x,
                      const double* y, std::size_t n_targets, NeighbourList& out) {
  CandidateLists c;
  c.build(cells, x, y, n_targets, kernel.support());
  c.filter(kernel, x, y, x, y, out);
}

void CandidateLists::build(const CellList& cells, const double* tx, const double* ty,
                           std::size_t n_targets, double reach) {
  const double r2max = reach * reach;
  const double* xs = cells.sorted_x();
  const double* ys = cells.sorted_y();
  // Visits the candidates of target i within reach, in cell order.
  auto each = [&](std::size_t i, auto&& f) {
    const double xi = tx[i], yi = ty[i];
    cells.for_each_candidate_range(xi, yi, [&](std::uint32_t k0, std::uint32_t k1) {
      for (std::uint32_t k = k0; k < k1; ++k) {
        const double dx = xi - xs[k], dy = yi - ys[k];
        if (dx * dx + dy * dy < r2max) f(cells.sorted(k));
      }
    });
  };
  start_.resize(n_targets + 1);
  start_[0] = 0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_targets; ++i) {
    std::uint32_t c = 0;
    each(i, [&](std::uint32_t) { ++c; });
    start_[i + 1] = c;
  }
  for (std::size_t i = 0; i < n_targets; ++i) start_[i + 1] += start_[i];
  j_.resize(start_[n_targets]);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n_targets; ++i) {
    std::uint32_t* b = j_.data() + start_[i];
    std::uint32_t* e = b;
    each(i, [&](std::uint32_t j) { *e++ = j; });
    // Index order (insertion sort: the cell order is nearly sorted on a lattice). It makes the
    // filtered lists, and every sum over them, independent of the positions at the build.
    for (std::uint32_t* p = b + 1; p < e; ++p)
      for (std::uint32_t* q = p; q > b && q[-1] > q[0]; --q) std::swap(q[-1], q[0]);
  }
}

void CandidateLists::filter(const CubicSpline& kernel, const double* tx, const double* ty,
                            const double* x, const double* y, NeighbourList& out) const {
  const std::size_t n_targets = start_.size() - 1;
  const double r2max = kernel.support() * kernel.support();
  out.first.resize(n_targets);
  out.last.resize(n_targets);
  if (out.j.size() < j_.size()) {  // grows only: room for every candidate
    out.j.resize(j_.size());
    out.w.resize(j_.size());
    out.f.resize(j_.size());
  }
  std::size_t pairs = 0;
  // Each thread fills its block of targets densely from the block's first candidate slot.
#pragma omp parallel reduction(+ : pairs)
  {
    const std::size_t T = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t i0 = n_targets * t / T, i1 = n_targets * (t + 1) / T;
    // Raw pointers: the stores to the lists then cannot alias start_ or j_ for the compiler.
    const std::uint32_t* start = start_.data();
    const std::uint32_t* cand = j_.data();
    std::uint32_t* oj = out.j.data();
    double* ow = out.w.data();
    std::size_t q = start[i0];
    for (std::size_t i = i0; i < i1; ++i) {
      const double xi = tx[i], yi = ty[i];
      const std::size_t q0 = q;
      out.first[i] = static_cast<std::uint32_t>(q0);
      // Compaction without a branch (in a flow, whether a candidate is in is a coin toss for
      // the branch predictor): every candidate is written, and kept if it is within 2h; r^2
      // waits in w. Then W and F over the kept ones, a vectorised loop.
      const std::uint32_t c1 = start[i + 1];
      for (std::uint32_t c = start[i]; c < c1; ++c) {
        const std::uint32_t j = cand[c];
        const double dx = xi - x[j], dy = yi - y[j], r2 = dx * dx + dy * dy;
        oj[q] = j;
        ow[q] = r2;
        q += r2 < r2max ? 1 : 0;
      }
      kernel.w_and_f_inside(ow + q0, out.f.data() + q0, q - q0);
      out.last[i] = static_cast<std::uint32_t>(q);
    }
    pairs += q - start_[i0];
  }
  out.n_pairs = pairs;
}

}  // namespace crownsph
