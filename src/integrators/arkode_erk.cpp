#include "crownsph/integrators/arkode_erk.hpp"

#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_erkstep.h>

#include <cmath>
#include <stdexcept>

#include "crownsph/error.hpp"

namespace crownsph {

namespace {

void check(int flag, const char* call) {
  sun::check(flag, call, ERKStepGetReturnFlagName);
}

int rhs_tramp(double t, N_Vector y, N_Vector yd, void* self) {
  return static_cast<ArkodeErk*>(self)->rhs(t, y, yd);
}
int stab_tramp(N_Vector y, double /*t*/, double* dt, void* self) {
  return static_cast<ArkodeErk*>(self)->stability(y, dt);
}
int post_tramp(double t, N_Vector y, void* self) {
  return static_cast<ArkodeErk*>(self)->post_step(t, y);
}

// ARKODE 6.4 takes a CFL fraction below 1 only; the stability function returns the scene's bound
// divided by this fraction, so the step is capped at the scene's `cfl`, whatever its size.
constexpr double kCflFraction = 0.5;

int controller_id(const std::string& c) {
  if (c == "PID") return 0;
  if (c == "PI") return 1;
  if (c == "I") return 2;
  return 3;  // Gustafsson's explicit controller
}

}  // namespace

bool erk_table_needs_fresh_evaluation(const ErkTable& t) {
  return t.c[t.stages - 1] == 1.0 && !t.fsal();
}

bool erk_table_needs_fresh_evaluation(const std::string& name) {
  return erk_table_needs_fresh_evaluation(erk_table(name));
}

ArkodeErk::ArkodeErk(OdeProblem problem, const double* y0, double t0, const ErkOptions& options)
    : pb_(std::move(problem)),
      opt_(options),
      y_(std::make_unique<sun::Vector>(pb_.size, ctx_, pb_.comm)),
      atol_(std::make_unique<sun::Vector>(pb_.size, ctx_, pb_.comm)),
      t_(t0),
      t_last_step_(t0) {
  const ErkTable spec = erk_table(opt_.table);
  table_ = make_butcher_table(spec);
  std::copy(y0, y0 + pb_.size, y_->data());
  mem_ = ERKStepCreate(rhs_tramp, t0, y_->get(), ctx_.get());
  if (!mem_) throw SystemError("ERKStepCreate failed");
  check(ERKStepSetUserData(mem_, this), "ERKStepSetUserData");
  check(ERKStepSetTable(mem_, table_.get()), "ERKStepSetTable");
  check(ERKStepSetMaxNumSteps(mem_, 100'000'000L), "ERKStepSetMaxNumSteps");
  if (opt_.dt_fixed > 0) {
    check(ERKStepSetFixedStep(mem_, opt_.dt_fixed), "ERKStepSetFixedStep");
  } else {
    set_tolerances();
    check(ERKStepSetAdaptivityMethod(mem_, controller_id(opt_.controller), 1, 0, nullptr),
          "ERKStepSetAdaptivityMethod");
    if (opt_.stability_limit) {
      check(ERKStepSetStabilityFn(mem_, stab_tramp, this), "ERKStepSetStabilityFn");
      check(ERKStepSetCFLFraction(mem_, kCflFraction), "ERKStepSetCFLFraction");
      // ARKODE does not call the stability function for the first step: give it the bound.
      std::vector<double> f0(pb_.size);
      pb_.rhs(t0, y_->data(), f0.data());
      ++stats_.rhs_evals;
      check(ERKStepSetInitStep(mem_, pb_.stable_dt()), "ERKStepSetInitStep");
    }
    // A resumed run continues with the step size it had reached.
    if (opt_.initial_dt > 0) check(ERKStepSetInitStep(mem_, opt_.initial_dt), "ERKStepSetInitStep");
  }
  // The post-processing function runs the step hooks and, being set, also makes ARKODE 6.4.1
  // evaluate f afresh after each step, which the affected tables need (header). In reset mode
  // it is set only where the table needs it: the hooks then run after each ARK_ONE_STEP call.
  fresh_evaluation_ = erk_table_needs_fresh_evaluation(spec) && opt_.sundials_311_workaround;
  if (!opt_.reset_mode || fresh_evaluation_)
    check(ERKStepSetPostprocessStepFn(mem_, post_tramp), "ERKStepSetPostprocessStepFn");
}

ArkodeErk::~ArkodeErk() {
  ERKStepFree(&mem_);
}

int ArkodeErk::rhs(double t, N_Vector y, N_Vector ydot) {
  return parked_.guard([&] {
    pb_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    ++stats_.rhs_evals;
    return 0;
  });
}

int ArkodeErk::stability(N_Vector /*y*/, double* dt) {
  // The scene's bound (at its Courant number, which may exceed 1: a table's limit can reach
  // C = 12), divided by the fraction ARKODE multiplies it with.
  *dt = pb_.stable_dt() / kCflFraction;
  return 0;
}

void ArkodeErk::record_step(double t_new) {
  // The step is the time advanced since the last accepted step: ERKStepGetLastStep is not yet
  // updated when the post-processing function runs.
  const double h = t_new - t_last_step_;
  t_last_step_ = t_new;
  long exp_steps = 0;
  check(ERKStepGetNumExpSteps(mem_, &exp_steps), "ERKStepGetNumExpSteps");
  const bool limited = exp_steps > stats_.stability_limited_steps;
  stats_.record_step(h, limited);
  stats_.stability_limited_steps = exp_steps;
  if (pb_.step_log) {
    double err = -1;
    if (opt_.dt_fixed <= 0) {
      sun::Vector e(pb_.size, ctx_, pb_.comm), w(pb_.size, ctx_, pb_.comm);
      check(ERKStepGetEstLocalErrors(mem_, e.get()), "ERKStepGetEstLocalErrors");
      check(ERKStepGetErrWeights(mem_, w.get()), "ERKStepGetErrWeights");
      err = N_VWrmsNorm(e.get(), w.get());
    }
    long nef = 0;
    check(ERKStepGetNumErrTestFails(mem_, &nef), "ERKStepGetNumErrTestFails");
    pb_.step_log(t_new, h, err, limited, nef - logged_failures_);
    logged_failures_ = nef;
  }
}

int ArkodeErk::post_step(double t, N_Vector y) {
  return parked_.guard([&] {
    record_step(t);
    if (opt_.reset_mode) return 0;  // the hooks run in advance_to
    if (!pb_.after_step) return 0;
    try {
      pb_.after_step(t, N_VGetArrayPointer(y), stats_.steps);
    } catch (...) {
      // The step was taken, but ERKStepEvolve will return without copying it out: keep its
      // state and time, so that a final frame (interruption, blow-up) shows the step reached.
      const double* src = N_VGetArrayPointer(y);
      if (src != y_->data()) std::copy(src, src + pb_.size, y_->data());
      t_ = t;
      throw;
    }
    return 0;
  });
}

void ArkodeErk::set_tolerances() {
  for (std::size_t k = 0; k < pb_.size; ++k)
    atol_->data()[k] = opt_.rtol * opt_.atol_scale * pb_.scale[k];
  check(ERKStepSVtolerances(mem_, opt_.rtol, atol_->get()), "ERKStepSVtolerances");
}

// ERKStepResize keeps the step size and the controller's history; the tolerance vector must be
// given again (ARKODE's documentation), and the stop time is set by every advance_to.
void ArkodeErk::resize(const double* y, std::size_t n, const std::vector<double>& scale) {
  pb_.size = n;
  pb_.scale = scale;
  y_ = std::make_unique<sun::Vector>(n, ctx_, pb_.comm);
  atol_ = std::make_unique<sun::Vector>(n, ctx_, pb_.comm);
  std::copy(y, y + n, y_->data());
  check(ERKStepResize(mem_, y_->get(), 1.0, t_, nullptr, nullptr), "ERKStepResize");
  if (opt_.dt_fixed <= 0) set_tolerances();
}

void ArkodeErk::restart(const double* y) {
  std::copy(y, y + pb_.size, y_->data());
  check(ERKStepReset(mem_, t_, y_->get()), "ERKStepReset");
}

void ArkodeErk::advance_to(double t_stop) {
  if (t_stop <= t_) return;
  check(ERKStepSetStopTime(mem_, t_stop), "ERKStepSetStopTime");
  while (t_ < t_stop) {
    double t_reached = t_;
    const int flag = ERKStepEvolve(mem_, t_stop, y_->get(), &t_reached,
                                   opt_.reset_mode ? ARK_ONE_STEP : ARK_NORMAL);
    parked_.rethrow();  // a blow-up found by a hook, or an exception of f
    check(flag, "ERKStepEvolve");
    t_ = t_reached;
    if (opt_.reset_mode) {
      if (!fresh_evaluation_) record_step(t_);
      if (pb_.after_step && pb_.after_step(t_, y_->data(), stats_.steps)) {
        check(ERKStepReset(mem_, t_, y_->get()), "ERKStepReset");
        check(ERKStepSetStopTime(mem_, t_stop), "ERKStepSetStopTime");  // 6.4.1: Reset clears it
      }
    }
  }
  long nef = 0;
  check(ERKStepGetNumErrTestFails(mem_, &nef), "ERKStepGetNumErrTestFails");
  stats_.error_test_failures = nef;
}

}  // namespace crownsph
