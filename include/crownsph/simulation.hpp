#pragma once
// Runs a Scene: layout -> right-hand side -> integrator -> observers at output times.
#include <functional>
#include <memory>
#include <string>

#include "crownsph/integrators/integrator.hpp"
#include "crownsph/io/output.hpp"
#include "crownsph/layout.hpp"
#include "crownsph/rhs.hpp"
#include "crownsph/scene.hpp"

namespace crownsph {

struct Progress {
  double t, end_time;
  long steps;
  double wall_seconds;
};

struct RunOptions {
  std::string out_dir;
  std::function<void(const Progress&)> on_progress;  // after every step
};

struct RunResult {
  std::string status;  // "finished" | "unstable" | "failed"
  std::string message;
  int exit_code = 0;  // 0, 3 unstable, 4 system error
  IntegratorStats stats;
  double wall_seconds = 0, rhs_seconds = 0;
  long mls_applications = 0;
};

class Simulation {
 public:
  explicit Simulation(const Scene& scene);
  const Layout& layout() const { return layout_; }
  RightHandSide& rhs() { return *rhs_; }
  RunResult run(const RunOptions& options);

 private:
  Frame make_frame(const double* y, double t, long step, double dt);
  const Scene& scene_;
  Layout layout_;
  std::unique_ptr<RightHandSide> rhs_;
};

// Throws InputError when the scene names an integrator setting that does not exist (an
// unknown ARKODE table).
void check_integrator_choice(const Scene& scene);

// The integrator a scene asks for, on a problem and an initial state.
std::unique_ptr<Integrator> make_integrator(const Scene& scene, OdeProblem problem,
                                            const double* y0, double t0);

// Writes summary.json for a run (status "running" while it runs).
void write_summary(const std::string& dir, const Scene& scene, const Layout& layout,
                   const RunResult& r);

}  // namespace crownsph
