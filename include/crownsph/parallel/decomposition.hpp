#pragma once
// A run split over processes (MPI ranks): slabs along x, each process owning the fluid particles
// whose x lies in its slab and the walls whose R-particle does (an I-particle goes with its foot,
// through which it extrapolates). The owned particles of a process keep their global order, so
// that its part of the state is a subsequence of the single-process state.
//
// Ownership is a matter of cost, not of correctness: a particle that drifts out of its slab is
// still computed right, because the halo is chosen from where the particles are (ghosts.hpp).
// The run re-partitions (migrate) when a particle has drifted far or the counts drift apart.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "crownsph/layout/layout.hpp"
#include "crownsph/parallel/communicator.hpp"

namespace crownsph {

struct Decomposition {
  std::vector<double> edges;       // process r owns x in [edges[r], edges[r + 1]) [m]
  std::vector<std::size_t> fluid;  // global indices of this process's fluid, ascending
  std::vector<std::size_t> walls;  // of its walls (into the layout's WallSet), ascending
  std::vector<long> fluid_counts;  // per process
  std::size_t nf_global = 0;
  // The most fluid particles on one process over the mean (1: balanced).
  double imbalance() const;
  // False where ties of x (a lattice column is one x) leave a process without fluid.
  bool every_slab_holds_fluid() const;
};

// Slabs of (nearly) equal fluid counts, from the fluid's x in the global state y (5 nf, rhs.hpp;
// x wrapped into a periodic box). Every process computes the same edges from the same y.
Decomposition decompose(const Layout& global, const double* y, const Communicator& comm);

// This process's particles as a layout of their own: its fluid (initial state from y_global)
// and its walls, foot indices renumbered into its wall set.
Layout local_layout(const Layout& global, const Decomposition& d, const double* y_global);

// This process's part of a global state (five blocks of nf_global), and back: on the root the
// global state from every process's part (empty elsewhere). Collective.
std::vector<double> local_part(const double* y_global, const Decomposition& d);
std::vector<double> gather_state(const double* y_local, const Decomposition& d,
                                 const Communicator& comm);

// How far the farthest fluid particle of this process lies outside its slab [m] (0 inside).
double slab_overshoot(const double* y_local, const Decomposition& d, const GhostSpec& g,
                      const Communicator& comm);

// The most fluid particles that one slab holds now (by the particles' current x, whichever
// process owns them), over the mean: what the counts would be if ownership followed the
// particles (1: balanced). Collective.
double slab_imbalance(const double* y_local, const Decomposition& d, const GhostSpec& g,
                      const Communicator& comm);

}  // namespace crownsph
