#pragma once
// Cell-linked list; Verlet candidate lists built from it (reused while particles move less than
// half the skin); and per-particle neighbour lists (CSR) filtered from the candidates at each
// evaluation, carrying the kernel value and gradient of each pair, so that every pass reuses them.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "crownsph/kernel.hpp"
#include "crownsph/layout.hpp"

namespace crownsph {

class CellList {
 public:
  // O(N) counting sort of particles over `box` into cells of size reach / split, so that every
  // particle within `reach` of a point lies in the (2 split + 1)^2 cells around it. Particles
  // outside the box (or non-finite) are counted and left out; nothing is read out of bounds.
  void build(const double* x, const double* y, std::size_t n, const Box& box, double reach,
             int split = 1);

  std::size_t outside() const { return outside_; }
  double cell() const { return 1.0 / inv_cell_; }

  // Calls f(k0, k1) for the up to 2 split + 1 contiguous ranges of sorted positions [k0, k1)
  // that make up the cells around (px, py): a row of cells is one range.
  template <class F>
  void for_each_candidate_range(double px, double py, F&& f) const {
    const double pad = split_ * cell();
    if (!(px >= box_.x_min - pad && px <= box_.x_max + pad && py >= box_.y_min - pad &&
          py <= box_.y_max + pad))
      return;  // far outside (or NaN): no candidates, and no out-of-range cast
    const long ci = cell_of(px, box_.x_min), cj = cell_of(py, box_.y_min);
    const long a0 = std::max(ci - split_, 0L), a1 = std::min(ci + split_, nx_ - 1);
    if (a0 > a1) return;
    for (long b = std::max(cj - split_, 0L); b <= std::min(cj + split_, ny_ - 1); ++b)
      f(start_[static_cast<std::size_t>(b * nx_ + a0)],
        start_[static_cast<std::size_t>(b * nx_ + a1 + 1)]);
  }

  // Calls f(j) for every particle j in the 3x3 cells around (px, py), in cell order.
  template <class F>
  void for_each_candidate(double px, double py, F&& f) const {
    for_each_candidate_range(px, py, [&](std::uint32_t k0, std::uint32_t k1) {
      for (std::uint32_t k = k0; k < k1; ++k) f(sorted_[k]);
    });
  }

  // Sorted order: particle index and its position, contiguous per cell.
  std::uint32_t sorted(std::uint32_t k) const { return sorted_[k]; }
  const double* sorted_x() const { return xs_.data(); }
  const double* sorted_y() const { return ys_.data(); }

 private:
  long cell_of(double v, double lo) const {
    return static_cast<long>(std::floor((v - lo) * inv_cell_));
  }

  Box box_{};
  double inv_cell_ = 0.0;
  long nx_ = 0, ny_ = 0, split_ = 1;
  std::size_t outside_ = 0;
  std::vector<std::uint32_t> start_, sorted_, cell_id_;
  std::vector<double> xs_, ys_;
};

// Neighbours j of each target i (targets are particles 0..n_targets-1) with |r_ij| < 2h,
// self included, at slots [first[i], last[i]). The slots of consecutive targets are
// contiguous within each thread's block of targets; between blocks there is unused room.
// Pair data: W_ij and F(r_ij), from which a pass forms grad_i W_ij = F r_ij with the
// r_ij = r_i - r_j it reads anyway (20 bytes a pair instead of 28; docs/performance.md).
struct NeighbourList {
  std::vector<std::uint32_t> first, last;  // n_targets each
  std::vector<std::uint32_t> j;
  std::vector<double> w, f;
  std::size_t n_pairs = 0;
  std::size_t pairs() const { return n_pairs; }
  std::uint32_t count(std::size_t i) const { return last[i] - first[i]; }
};

// Verlet candidate lists (docs/performance.md): for each target point t, every particle within
// `reach` = 2h + skin of it when the lists were built, in index order. While no particle has
// moved more than skin / 2 since, they hold every pair closer than 2h, and filter() gives
// exactly the neighbour list of a fresh search, in index order: the result depends on the
// current positions only, never on when the lists were built.
class CandidateLists {
 public:
  // Targets are points (tx[i], ty[i]), i < n_targets; a non-finite point gets no candidates.
  void build(const CellList& cells, const double* tx, const double* ty, std::size_t n_targets,
             double reach);
  // The neighbours within the kernel's support at the current positions, with W and F.
  void filter(const CubicSpline& kernel, const double* tx, const double* ty, const double* x,
              const double* y, NeighbourList& out) const;
  std::size_t candidates() const { return j_.size(); }

 private:
  std::vector<std::uint32_t> start_;  // n_targets + 1: target i owns j_[start_[i], start_[i+1])
  std::vector<std::uint32_t> j_;
};

// Builds `out` for targets 0..n_targets-1 over all n particles: a fresh search (cells built
// with a reach of at least the support), the same lists as CandidateLists give.
void build_neighbours(const CellList& cells, const CubicSpline& kernel, const double* x,
                      const double* y, std::size_t n_targets, NeighbourList& out);

}  // namespace crownsph
