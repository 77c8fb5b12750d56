#pragma once
// Runs a Scene: layout -> right-hand side -> integrator -> observers at output times.
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "crownsph/integrators/integrator.hpp"
#include "crownsph/io/output.hpp"
#include "crownsph/layout/layout.hpp"
#include "crownsph/parallel/communicator.hpp"
#include "crownsph/rhs/rhs.hpp"
#include "crownsph/scene/scene.hpp"

namespace crownsph {

struct Progress {
  double t, end_time;
  long steps;
  double wall_seconds;
};

struct RunOptions {
  std::string out_dir;
  bool resume = false;  // continue from the last complete frame in out_dir
  std::function<void(const Progress&)> on_progress;  // after every step
  // Set (to the signal number) by a signal handler: the run finishes its step, writes a frame
  // and stops with status "interrupted" and exit code 128 + signal.
  const std::atomic<int>* stop_signal = nullptr;
  // Threads: at most OpenMP's count (OMP_NUM_THREADS), fewer while other processes keep cores
  // busy (parallel/thread_governor.hpp); false: exactly OpenMP's count (--fixed-threads).
  bool adaptive_threads = true;
  std::function<void(const std::string&)> on_note;  // one-line notes (thread count changes)
  // The processes the run is split over (parallel/decomposition.hpp); every one calls run()
  // alike. Only the first writes files; all return the same status.
  Communicator comm;
  // Re-partition (at frames, where the integrator can resize: pc and arkode-erk) when a fluid
  // particle is this far outside its process's slab, in units of h, or when the slabs hold counts
  // (by the particles' x) of which the largest exceeds the mean by the factor `rebalance`.
  double migrate_overshoot = 4.0, rebalance = 1.2;
};

struct RunResult {
  std::string status;  // "finished" | "unstable" | "interrupted" | "failed" (a write failed)
  std::string message;
  int exit_code = 0;         // 0, 3 unstable, 4 failed, 128 + signal interrupted
  double resumed_from = -1;  // time of the frame a resumed run started from [s]
  IntegratorStats stats;
  double wall_seconds = 0, rhs_seconds = 0;
  long mls_applications = 0;
  long list_rebuilds = 0;  // Verlet candidate lists rebuilt (docs/performance.md)
  std::vector<std::pair<std::string, long>> term_counters;  // the terms' own counts, by name
  int max_threads = 1, cores = 1;
  // Over processes (docs/performance.md, "Over processes"); zero on one.
  int processes = 1;
  long migrations = 0;                     // re-partitions
  double halo_fraction = 0;                // halo particles over fluid particles (mean)
  double bytes_per_evaluation = 0;         // point-to-point, summed over the processes
  double exchanges_per_evaluation = 0;     // messages, summed over the processes
  double collectives_per_evaluation = 0;   // reductions, broadcasts, gathers, per process
  double gather_seconds = 0;               // gathering the state for frames
  std::vector<double> seconds_at_threads;  // [n]: wall seconds spent on n threads
};

class Simulation {
 public:
  explicit Simulation(const Scene& scene);
  const Layout& layout() const { return layout_; }
  RightHandSide& rhs() { return *rhs_; }
  RunResult run(const RunOptions& options);
  // The explicit step bound (MODEL.md section 4) at the initial state [s]: one evaluation.
  double initial_step_bound();
  // Refuses (InputError naming output.end_time) a run whose step bound at t = 0 would need more
  // than limits.max_steps steps to reach the end time; fixed steps are checked with the scene.
  void check_step_count();

 private:
  Frame make_frame(const double* y, double t, long step, double dt);
  void open_output(OutputWriter& out) const;  // the run's attributes in particles.h5
  const Scene& scene_;
  Layout layout_;
  std::unique_ptr<RightHandSide> rhs_;
};

// Where a run stops its integrator: output times (a frame) and MLS times t_k = k interval (the
// MLS re-initialisation, then a restart), merged where they lie within 1e-9 interval of each
// other so that no zero-length or denormal step is taken. Only stops after `after` (the start
// or resume time), except an MLS time at `after` itself: a frame written there holds the state
// before its MLS, so a resume from it applies that MLS first. MLS times stop short of the end.
struct Stop {
  double t;
  bool output, mls;
};
std::vector<Stop> stop_schedule(const std::vector<double>& outputs, double mls_interval,
                                double after);

// The fluid state y (rhs.hpp's layout) held by a frame of `dir`, for the layout's particles;
// throws SystemError when the frame holds other particles than the layout makes.
void fluid_state_from_frame(const Frame& f, const Layout& layout, const std::string& dir,
                            double* y);

// Throws InputError when the scene names an integrator setting that does not exist (an
// unknown ARKODE table).
void check_integrator_choice(const Scene& scene);

// Estimated peak memory of a run [bytes]: particle arrays (doubled with a symmetry plane),
// neighbour lists (~25 pairs of 28 bytes per particle), and the integrator's state vectors.
double estimate_memory_bytes(const Scene& scene, const Layout& layout);

// Writes summary.json for a run (status "running" while it runs).
void write_summary(const std::string& dir, const Scene& scene, const Layout& layout,
                   const RunResult& r);

}  // namespace crownsph
