#pragma once
// The right-hand side f(t, y) of the ODE system for the fluid state y (MODEL.md section 2):
// neighbour lists for the positions in y, wall values, then only the enabled terms.
//
// State layout (also the N_Vector's): five blocks of nf doubles, y = [x | y | u | v | rho].
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "crownsph/ghosts/ghosts.hpp"
#include "crownsph/kernel/kernel.hpp"
#include "crownsph/layout/layout.hpp"
#include "crownsph/model/particles.hpp"
#include "crownsph/model/passes.hpp"
#include "crownsph/neighbours/neighbours.hpp"
#include "crownsph/scene/scene.hpp"
#include "crownsph/terms/term.hpp"
#include "crownsph/walls/walls.hpp"

namespace crownsph {

// The fixed passes of every evaluation; each enabled term's time follows them, by its name.
enum Pass : int { kPassSetup, kPassLists, kPassNeighbours, kPassWalls, kPassForces, kPassMls };
inline constexpr int kFixedPasses = 6;

struct PassStats {
  std::vector<std::string> names{"setup", "lists", "neighbours", "walls", "forces", "mls"};
  std::vector<long> runs = std::vector<long>(kFixedPasses, 0);         // how often each ran
  std::vector<double> seconds = std::vector<double>(kFixedPasses, 0);  // wall time inside each
  // Runs of the pass named `name` (0 if there is none).
  long runs_of(const std::string& name) const;
};

ModelParams model_params(const Scene& scene, const Layout& layout);

class RightHandSide {
 public:
  // Composes the terms that `scene` turns on (term.hpp). `layout` holds this process's particles
  // (all of them for a run on one process); with other processes in `comm`, the halo of their
  // particles comes through the ghosts, and every evaluation is collective.
  RightHandSide(const Scene& scene, const Layout& layout, const Communicator& comm = {});

  std::size_t n_fluid() const { return nf_; }
  // The layout it was made with now holds other particles (a run re-partitioned over its
  // processes): take them. The next evaluation rebuilds the lists.
  void repartition();
  std::size_t state_size() const { return 5 * nf_; }

  // f(t, y): reads only y (not t: the model is autonomous) and writes ydot.
  void evaluate(double t, const double* y, double* ydot);

  // Replaces the densities in y by the MLS densities (10) of that state.
  MlsStats reinitialise_density(double* y);

  // Fills the particle arrays (positions, walls, pressures) for state y, without the force
  // sums; used by output to write wall values of a frame.
  void prepare(const double* y);

  // The explicit step bound at the state of the last evaluation (MODEL.md section 4): the
  // acoustic and force bounds, and each enabled term's, by its bound name, over every process.
  struct Bounds {
    double acoustic, force;
    std::vector<std::pair<std::string, double>> terms;
    double min() const;
    double of(const std::string& name) const;  // infinity if no enabled term sets it
  };
  Bounds bounds(const IntegratorSpec& ig) const;

  const ParticleArrays& particles() const { return P_; }
  const Ghosts& ghosts() const { return ghosts_; }
  const Communicator& comm() const { return comm_; }
  // Neighbour pairs (self included) that the last evaluation summed over, of the fluid and
  // the wall particles.
  std::size_t pairs() const { return pairs_; }
  const PassStats& stats() const { return stats_; }
  const ForceInfo& last_info() const { return info_; }
  const ModelParams& params() const { return mp_; }
  long evaluations() const { return evaluations_; }
  // The enabled terms' counters, as "term.counter" (e.g. antuono's gradient fallbacks).
  std::vector<std::pair<std::string, long>> term_counters() const;
  // How often the candidate lists were rebuilt (at most once per evaluation or MLS pass).
  long rebuilds() const { return rebuilds_; }
  // The next evaluation rebuilds the candidate lists, as if particles had moved (benchmarks).
  void invalidate_lists() { built_ = false; }
  // Whether the force pass filters the fluid's candidates on the fly (the default where no
  // other pass needs the fluid's lists) or reads stored lists. Both give the same bits; the
  // switch is for the test that checks it and for benchmarks.
  void set_pairs_on_the_fly(bool on) { fused_ = on && can_fuse(); }
  bool pairs_on_the_fly() const { return fused_; }

 private:
  // fluid_lists: filter the fluid's neighbour lists too (not needed when the force pass,
  // the only pass that uses them, filters its candidates on the fly).
  void prepare(const double* y, bool fluid_lists);
  void fit_scratch();
  // Only the force pass reads the fluid's lists: no enabled term declares it needs them.
  bool can_fuse() const { return !needs_.fluid_lists; }
  void run_term_fields();
  void run_term_rates(double* ydot);
  void load(const double* y);
  void wrap_periodic(const double* y);
  bool lists_valid() const;
  void rebuild_lists(const double* y);
  Box own_extent() const;

  ModelParams mp_;
  WallParams wp_;  // the walls' own settings (walls.hpp)
  const Layout& layout_;
  Communicator comm_;
  // Over processes: each particle's place in the one-process order (own fluid: its global
  // number; walls after the fluid; halo and images from Ghosts::select), by which every
  // neighbour list is sorted, so that f gives the one-process bits. Empty on one process.
  std::vector<double> key_;
  bool walls_anywhere_;  // on any process: the wall pass is collective (its ghosts' refresh)
  std::vector<MadeTerm> terms_;  // the enabled terms, in registry order
  TermNeeds needs_;              // what any of them needs
  unsigned pair_bits_ = 0;       // the pair terms they turn on
  PairCoefficients pair_coefficients_;
  Kernel kernel_;
  std::size_t nf_;
  ParticleArrays P_;
  Ghosts ghosts_;
  std::vector<double> shift_x_, shift_y_;  // periodic wraps of each fluid particle since t = 0 [m]
  // Verlet lists: candidates within 2h + skin, rebuilt once a particle has moved skin / 2.
  double skin_;
  // No pass but the forces needs the fluid's lists: the force pass filters the candidates of
  // each particle into a per-thread scratch instead (PairSource).
  bool fused_;
  std::vector<PairSource::Scratch> scratch_;
  std::size_t pairs_ = 0;
  CellList cells_;
  CandidateLists candidates_, probe_candidates_;
  std::vector<double> probe_x_, probe_y_;  // NaN for R-particles: they have no probe
  std::vector<double> x_built_, y_built_;  // fluid positions at the last rebuild
  std::vector<double> ring_m_;     // axisymmetric: each fluid ring's mass per radian [kg/rad]
  std::size_t outside_built_ = 0;  // particles outside the search box then
  bool built_ = false;
  long rebuilds_ = 0;
  NeighbourList nl_, probe_nl_;
  ForceInfo info_;
  PassStats stats_;
  long evaluations_ = 0;
};

// Packs the initial fluid state into y (size 5 nf).
void pack_initial_state(const FluidSet& fluid, double* y);

}  // namespace crownsph
