#include "crownsph/integrators/cvode_adams.hpp"

#include <cvode/cvode.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "crownsph/error.hpp"

namespace crownsph {

namespace {
void check(int flag, const char* call) {
  sun::check(flag, call, CVodeGetReturnFlagName);
}
int rhs_tramp(double t, N_Vector y, N_Vector yd, void* self) {
  return static_cast<CvodeAdams*>(self)->rhs(t, y, yd);
}
}  // namespace

CvodeAdams::CvodeAdams(OdeProblem problem, const double* y0, double t0, const CvodeOptions& options)
    : pb_(std::move(problem)),
      opt_(options),
      y_(pb_.size, ctx_, pb_.comm),
      atol_(pb_.size, ctx_, pb_.comm),
      t_(t0) {
  std::copy(y0, y0 + pb_.size, y_.data());
  mem_ = CVodeCreate(CV_ADAMS, ctx_.get());
  if (!mem_) throw SystemError("CVodeCreate failed");
  check(CVodeInit(mem_, rhs_tramp, t0, y_.get()), "CVodeInit");
  check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
  for (std::size_t k = 0; k < pb_.size; ++k)
    atol_.data()[k] = opt_.rtol * opt_.atol_scale * pb_.scale[k];
  check(CVodeSVtolerances(mem_, opt_.rtol, atol_.get()), "CVodeSVtolerances");
  nls_ = SUNNonlinSol_FixedPoint(y_.get(), 0, ctx_.get());
  if (!nls_) throw SystemError("SUNNonlinSol_FixedPoint failed");
  check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
  check(CVodeSetMaxOrd(mem_, opt_.max_order), "CVodeSetMaxOrd");
  check(CVodeSetMaxNumSteps(mem_, 100'000'000L), "CVodeSetMaxNumSteps");
  if (opt_.initial_dt > 0) check(CVodeSetInitStep(mem_, opt_.initial_dt), "CVodeSetInitStep");
}

CvodeAdams::~CvodeAdams() {
  CVodeFree(&mem_);
  if (nls_) SUNNonlinSolFree(nls_);
}

int CvodeAdams::rhs(double t, N_Vector y, N_Vector ydot) {
  return parked_.guard([&] {
    pb_.rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    ++stats_.rhs_evals;
    return 0;
  });
}

void CvodeAdams::restart(const double* y) {
  std::copy(y, y + pb_.size, y_.data());
  long nef = 0;  // CVodeReInit zeroes CVODE's counters: keep the failures counted so far
  check(CVodeGetNumErrTestFails(mem_, &nef), "CVodeGetNumErrTestFails");
  nef_offset_ += nef;
  check(CVodeReInit(mem_, t_, y_.get()), "CVodeReInit");
  ++restarts_;
}

void CvodeAdams::advance_to(double t_stop) {
  if (t_stop <= t_) return;
  check(CVodeSetStopTime(mem_, t_stop), "CVodeSetStopTime");
  while (t_ < t_stop) {
    double t_reached = t_;
    const int flag = CVode(mem_, t_stop, y_.get(), &t_reached, CV_ONE_STEP);
    parked_.rethrow();
    check(flag, "CVode");
    double h = 0;
    check(CVodeGetLastStep(mem_, &h), "CVodeGetLastStep");
    t_ = t_reached;
    stats_.record_step(h, false);
    if (pb_.step_log) {
      long nef = 0;
      check(CVodeGetNumErrTestFails(mem_, &nef), "CVodeGetNumErrTestFails");
      pb_.step_log(t_, h, -1.0, false, nef_offset_ + nef - logged_failures_);
      logged_failures_ = nef_offset_ + nef;
    }
    if (pb_.after_step && pb_.after_step(t_, y_.data(), stats_.steps)) {
      // Keep the error-test failures counted so far: CVodeReInit zeroes CVODE's counters.
      long nef = 0;
      check(CVodeGetNumErrTestFails(mem_, &nef), "CVodeGetNumErrTestFails");
      nef_offset_ += nef;
      check(CVodeReInit(mem_, t_, y_.get()), "CVodeReInit");
      check(CVodeSetStopTime(mem_, t_stop), "CVodeSetStopTime");
      ++restarts_;
    }
    long nef = 0;
    check(CVodeGetNumErrTestFails(mem_, &nef), "CVodeGetNumErrTestFails");
    stats_.error_test_failures = nef_offset_ + nef;
  }
}

}  // namespace crownsph
