#pragma once
// CVODE's variable-order Adams-Moulton method with a fixed-point (functional) iteration:
// non-stiff, no Jacobian. Stepped in CV_ONE_STEP mode so that the step hooks run after every
// step; an edit of the state (MLS) restarts the method with CVodeReInit (back to order 1).
#include "crownsph/integrators/integrator.hpp"
#include "crownsph/integrators/sundials.hpp"

struct _generic_SUNNonlinearSolver;

namespace crownsph {

struct CvodeOptions {
  double rtol = 1e-4, atol_scale = 1.0;
  int max_order = 12;
  double initial_dt = 0.0;  // > 0: the first step
};

class CvodeAdams final : public Integrator {
 public:
  CvodeAdams(OdeProblem problem, const double* y0, double t0, const CvodeOptions& options);
  ~CvodeAdams() override;
  std::string name() const override { return "cvode-adams"; }
  void advance_to(double t_stop) override;
  double time() const override { return t_; }
  const double* state() const override { return y_.data(); }
  void restart(const double* y) override;
  long restarts() const { return restarts_; }

  int rhs(double t, N_Vector y, N_Vector ydot);

 private:
  OdeProblem pb_;
  CvodeOptions opt_;
  sun::Context ctx_;
  sun::Vector y_, atol_;
  void* mem_ = nullptr;
  _generic_SUNNonlinearSolver* nls_ = nullptr;
  double t_;
  long restarts_ = 0;
  long nef_offset_ = 0;       // error-test failures before the last CVodeReInit
  long logged_failures_ = 0;  // error-test failures already reported to the step log
  sun::ParkedError parked_;
};

}  // namespace crownsph
