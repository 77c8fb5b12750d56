#pragma once
// The paper's predictor-corrector (MODEL.md section 4; Monaghan 1989):
//   psi^{n+1/2} = psi^n + dt/2 f(psi^n);  psi^{n+1/2} = psi^n + dt/2 f(psi^{n+1/2});
//   psi^{n+1} = 2 psi^{n+1/2} - psi^n.
// Second order; two evaluations per step. dt fixed, or the explicit bound at psi^n.
#include <vector>

#include "crownsph/integrators/integrator.hpp"

namespace crownsph {

class PredictorCorrector final : public Integrator {
 public:
  // dt_fixed = 0: adaptive from problem.stable_dt.
  PredictorCorrector(OdeProblem problem, const double* y0, double t0, double dt_fixed);
  std::string name() const override { return "pc"; }
  void advance_to(double t_stop) override;
  double time() const override { return t_; }
  const double* state() const override { return y_.data(); }
  void restart(const double* y) override { std::copy(y, y + pb_.size, y_.begin()); }
  bool resizable() const override { return true; }
  void resize(const double* y, std::size_t n, const std::vector<double>& scale) override;

 private:
  OdeProblem pb_;
  double t_, dt_fixed_;
  std::vector<double> y_, yh_, f_;
};

}  // namespace crownsph
