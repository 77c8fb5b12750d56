#pragma once
// Cell-linked list with cells of the kernel support, and per-particle neighbour lists (CSR)
// carrying the kernel value and gradient of each pair, so that every pass reuses them.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "crownsph/kernel.hpp"
#include "crownsph/layout.hpp"

namespace crownsph {

class CellList {
 public:
  // O(N) counting sort of particles into cells of size `cell` over `box`. Particles outside
  // the box (or non-finite) are counted and left out; nothing is read out of bounds.
  void build(const double* x, const double* y, std::size_t n, const Box& box, double cell);

  std::size_t outside() const { return outside_; }
  double cell() const { return 1.0 / inv_cell_; }

  // Calls f(j) for every particle j in the 3x3 cells around (px, py).
  template <class F>
  void for_each_candidate(double px, double py, F&& f) const {
    if (!(px >= box_.x_min - cell() && px <= box_.x_max + cell() && py >= box_.y_min - cell() &&
          py <= box_.y_max + cell()))
      return;  // far outside (or NaN): no candidates, and no out-of-range cast
    const long ci = cell_of(px, box_.x_min), cj = cell_of(py, box_.y_min);
    for (long b = cj - 1; b <= cj + 1; ++b) {
      if (b < 0 || b >= ny_) continue;
      for (long a = ci - 1; a <= ci + 1; ++a) {
        if (a < 0 || a >= nx_) continue;
        const std::size_t c = static_cast<std::size_t>(b * nx_ + a);
        for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) f(sorted_[k]);
      }
    }
  }

 private:
  long cell_of(double v, double lo) const {
    return static_cast<long>(std::floor((v - lo) * inv_cell_));
  }

  Box box_{};
  double inv_cell_ = 0.0;
  long nx_ = 0, ny_ = 0;
  std::size_t outside_ = 0;
  std::vector<std::uint32_t> start_, sorted_, cell_id_;
};

// Neighbours j of each target i (targets are particles 0..n_targets-1) with |r_ij| < 2h,
// self included. Pair data: W_ij and grad_i W_ij = F(r) r_ij.
struct NeighbourList {
  std::vector<std::uint32_t> offset;  // n_targets + 1
  std::vector<std::uint32_t> j;
  std::vector<double> w, gx, gy;
  std::size_t pairs() const { return j.size(); }
};

// Builds `out` for targets 0..n_targets-1 over all n particles, deterministic and independent
// of the number of threads (each target gathers its own list in cell order).
void build_neighbours(const CellList& cells, const CubicSpline& kernel, const double* x,
                      const double* y, std::size_t n_targets, NeighbourList& out);

}  // namespace crownsph
