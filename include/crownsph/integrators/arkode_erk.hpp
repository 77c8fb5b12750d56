#pragma once
// ARKODE's explicit Runge-Kutta stepper (ERKStep) with any table of erk_tables.hpp.
#include <memory>
#include <string>

#include "crownsph/integrators/erk_tables.hpp"
#include "crownsph/integrators/integrator.hpp"
#include "crownsph/integrators/sundials.hpp"

namespace crownsph {

struct ErkOptions {
  std::string table = "ARKODE_DORMAND_PRINCE_7_4_5";
  double rtol = 1e-4, atol_scale = 1.0;
  double dt_fixed = 0.0;           // > 0: fixed step, no error control
  std::string controller = "PID";  // PID | PI | I | Gustafsson
  bool stability_limit = true;     // ERKStepSetStabilityFn with the CFL bound
  bool reset_mode = false;         // MLS edits by ARK_ONE_STEP + ERKStepReset
  // In reset mode, still set a post-processing function for the tables of LLNL/sundials#311.
  // Only a test turns this off, to show the defect it avoids.
  bool sundials_311_workaround = true;
  double initial_dt = 0.0;  // > 0: the first step (a resumed run continues with its step size)
};

// True for tables whose last node is 1 but whose last stage is not the solution (not truly
// first-same-as-last): ARKODE 6.4.1 reuses that stage as f(y_{n+1}) (LLNL/sundials#311)
// unless a post-processing function is set.
bool erk_table_needs_fresh_evaluation(const ErkTable& t);
bool erk_table_needs_fresh_evaluation(const std::string& name);

class ArkodeErk final : public Integrator {
 public:
  ArkodeErk(OdeProblem problem, const double* y0, double t0, const ErkOptions& options);
  ~ArkodeErk() override;
  std::string name() const override { return "arkode-erk"; }
  void advance_to(double t_stop) override;
  double time() const override { return t_; }
  const double* state() const override { return y_->data(); }
  void restart(const double* y) override;
  bool resizable() const override { return true; }
  void resize(const double* y, std::size_t n, const std::vector<double>& scale) override;

  // Callbacks (public for the C trampolines).
  int rhs(double t, N_Vector y, N_Vector ydot);
  int stability(N_Vector y, double* dt);
  int post_step(double t, N_Vector y);

 private:
  void record_step(double t_new);
  void set_tolerances();
  OdeProblem pb_;
  ErkOptions opt_;
  sun::Context ctx_;
  std::unique_ptr<sun::Vector> y_, atol_;
  ButcherTable table_;
  void* mem_ = nullptr;
  double t_, t_last_step_;
  long logged_failures_ = 0;       // error-test failures already reported to the step log
  bool fresh_evaluation_ = false;  // the post-processing function is set in reset mode too
  sun::ParkedError parked_;
};

}  // namespace crownsph
