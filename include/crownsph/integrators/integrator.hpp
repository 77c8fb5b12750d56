#pragma once
// What every integrator sees: a vector and functions. No integrator knows about SPH.
#include <algorithm>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "crownsph/parallel/communicator.hpp"

namespace crownsph {

struct OdeProblem {
  std::size_t size = 0;  // of this process's part of y
  Communicator comm;     // the processes that hold the other parts (rhs and stable_dt: collective)
  // y' = f(t, y).
  std::function<void(double t, const double* y, double* ydot)> rhs;
  // The explicit stability bound on the step at the state of the last rhs evaluation [s].
  std::function<double()> stable_dt;
  // After every accepted step: may edit y in place (returns true if it did; the MLS
  // re-initialisation) and may throw RunError to stop the run.
  std::function<bool(double t, double* y, long step)> after_step;
  // Typical size of each component (d0 for positions, U for velocities, rho0 for densities):
  // absolute tolerances are rtol * atol_scale * scale.
  std::vector<double> scale;
  double cfl = 0.3;  // the Courant number inside stable_dt
  // Optional per-step record of each accepted step: time, step size, local error estimate
  // (WRMS norm; -1 if none), whether the explicit bound set the step, and how many attempts
  // the error test rejected since the previous accepted step.
  std::function<void(double t, double dt, double err, bool limited, long rejected)> step_log;
};

struct IntegratorStats {
  long steps = 0, rhs_evals = 0, error_test_failures = 0, stability_limited_steps = 0;
  long recorded = 0;  // steps taken by this integrator (steps may start above 0 on a resume)
  double dt_min = 0, dt_max = 0, dt_sum = 0;
  double last_dt = 0;
  void record_step(double dt, bool stability_limited) {
    dt_min = recorded++ == 0 ? dt : std::min(dt_min, dt);
    dt_max = std::max(dt_max, dt);
    dt_sum += dt;
    last_dt = dt;
    ++steps;
    stability_limited_steps += stability_limited;
  }
  double dt_mean() const { return recorded ? dt_sum / static_cast<double>(recorded) : 0.0; }
};

// Where an integrator starts: a fresh run (t = 0, no steps) or a resumed one, with the step
// count (step hooks count on) and the step size it had reached.
struct StartPoint {
  double t = 0.0;
  long steps = 0;
  double dt = 0.0;  // 0: unknown
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  // Advances to exactly t_stop (a stop time, not an interpolation).
  virtual void advance_to(double t_stop) = 0;
  virtual double time() const = 0;
  virtual const double* state() const = 0;
  // Replaces the state at the current time by `y` (the MLS re-initialisation at a fixed time)
  // and starts afresh from it: no history of the old state is used (ERKStepReset, CVodeReInit).
  virtual void restart(const double* y) = 0;
  // Continues at the current time from `y`, a state of another size (n values, `scale` their
  // typical sizes), keeping the step size and the error history: a run re-partitioned over its
  // processes. Only where resizable() (not CVODE: it cannot resize its Nordsieck history).
  virtual bool resizable() const { return false; }
  virtual void resize(const double* /*y*/, std::size_t /*n*/,
                      const std::vector<double>& /*scale*/) {}
  const IntegratorStats& stats() const { return stats_; }
  // Continue the step count of a resumed run (the integrator's own start is set at construction).
  void continue_count(long steps) { stats_.steps = steps; }

 protected:
  IntegratorStats stats_;
};

}  // namespace crownsph
