#include "crownsph/neighbours/neighbours.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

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
void build_neighbours(const CellList& cells, const Kernel& kernel, const double* x, const double* y,
                      std::size_t n_targets, NeighbourList& out) {
  CandidateLists c;
  c.build(cells, x, y, n_targets, kernel.support());
  c.filter(kernel, x, y, x, y, out);
}

void CandidateLists::build(const CellList& cells, const double* tx, const double* ty,
                           std::size_t n_targets, double reach, const Kind* kind,
                           std::size_t fluid_only_from, const double* key) {
  const double r2max = reach * reach;
  const double* xs = cells.sorted_x();
  const double* ys = cells.sorted_y();
  // Visits the candidates of target i within reach, in cell order.
  auto each = [&](std::size_t i, auto&& f) {
    const double xi = tx[i], yi = ty[i];
    const bool fluid_only = i >= fluid_only_from;
    cells.for_each_candidate_range(xi, yi, [&](std::uint32_t k0, std::uint32_t k1) {
      for (std::uint32_t k = k0; k < k1; ++k) {
        const double dx = xi - xs[k], dy = yi - ys[k];
        const std::uint32_t j = cells.sorted(k);
        if (dx * dx + dy * dy < r2max && (!fluid_only || kind[j] == Kind::Fluid)) f(j);
      }
    });
  };
  start_.resize(n_targets + 1);
  start_[0] = 0;
#pragma omp parallel for schedule(static, 256)  // chunks: wall targets have few candidates
  for (std::size_t i = 0; i < n_targets; ++i) {
    std::uint32_t c = 0;
    each(i, [&](std::uint32_t) { ++c; });
    start_[i + 1] = c;
  }
  max_count_ = 0;
  for (std::size_t i = 0; i < n_targets; ++i) {
    max_count_ = std::max(max_count_, start_[i + 1]);
    start_[i + 1] += start_[i];
  }
  j_.resize(start_[n_targets]);
#pragma omp parallel for schedule(static, 256)
  for (std::size_t i = 0; i < n_targets; ++i) {
    std::uint32_t* b = j_.data() + start_[i];
    std::uint32_t* e = b;
    each(i, [&](std::uint32_t j) { *e++ = j; });
    // Index order: it makes the filtered lists, and every sum over them, independent of the
    // positions at the build. (std::sort: an insertion sort took 1.5x as long in a run.)
    if (key)
      std::sort(b, e, [key](std::uint32_t p, std::uint32_t q) { return key[p] < key[q]; });
    else
      std::sort(b, e);
  }
}

void CandidateLists::filter(const Kernel& kernel, const double* tx, const double* ty,
                            const double* x, const double* y, NeighbourList& out,
                            std::size_t begin) const {
  const std::size_t n_targets = start_.size() - 1;
  out.first.resize(n_targets);
  out.last.resize(n_targets);
  const std::size_t skipped = std::min(begin, n_targets);
  std::fill_n(out.first.begin(), skipped, 0u);
  std::fill_n(out.last.begin(), skipped, 0u);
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
    const std::size_t m = n_targets - skipped;
    const std::size_t i0 = skipped + m * t / T, i1 = skipped + m * (t + 1) / T;
    std::size_t q = start_[i0];
    for (std::size_t i = i0; i < i1; ++i) {
      out.first[i] = static_cast<std::uint32_t>(q);
      q += filter_one(kernel, i, tx[i], ty[i], x, y, out.j.data() + q, out.w.data() + q,
                      out.f.data() + q);
      out.last[i] = static_cast<std::uint32_t>(q);
    }
    pairs += q - start_[i0];
  }
  out.n_pairs = pairs;
}

}  // namespace crownsph
