#include "crownsph/integrators/predictor_corrector.hpp"

#include <algorithm>
#include <cmath>

#include "crownsph/error.hpp"

namespace crownsph {

PredictorCorrector::PredictorCorrector(OdeProblem problem, const double* y0, double t0,
                                       double dt_fixed)
    : pb_(std::move(problem)),
      t_(t0),
      dt_fixed_(dt_fixed),
      y_(y0, y0 + pb_.size),
      yh_(pb_.size),
      f_(pb_.size) {}

void PredictorCorrector::resize(const double* y, std::size_t n, const std::vector<double>& scale) {
  pb_.size = n;
  pb_.scale = scale;
  y_.assign(y, y + n);
  yh_.resize(n);
  f_.resize(n);
}

void PredictorCorrector::advance_to(double t_stop) {
  const std::size_t n = pb_.size;
  while (t_ < t_stop) {
    pb_.rhs(t_, y_.data(), f_.data());
    double dt = dt_fixed_ > 0 ? dt_fixed_ : pb_.stable_dt();
    const bool limited = dt_fixed_ <= 0;
    if (!(dt > 0) || !std::isfinite(dt))
      throw RunError("t = " + std::to_string(t_) + " s: predictor-corrector step size is " +
                     std::to_string(dt));
    // Land exactly on t_stop; avoid a sliver of a last step by splitting the remainder.
    const double rest = t_stop - t_;
    if (dt >= rest * (1 - 1e-10))
      dt = rest;
    else if (dt > 0.5 * rest)
      dt = 0.5 * rest;
    const double half = 0.5 * dt;
    for (std::size_t k = 0; k < n; ++k) yh_[k] = y_[k] + half * f_[k];  // predictor
    pb_.rhs(t_ + half, yh_.data(), f_.data());
    for (std::size_t k = 0; k < n; ++k) {
      const double corrected = y_[k] + half * f_[k];  // corrector
      y_[k] = 2.0 * corrected - y_[k];                // update
    }
    stats_.rhs_evals += 2;
    t_ = dt == rest ? t_stop : t_ + dt;
    stats_.record_step(dt, limited);
    if (pb_.step_log) pb_.step_log(t_, dt, -1.0, limited, 0);  // no error estimate
    if (pb_.after_step) pb_.after_step(t_, y_.data(), stats_.steps);
  }
}

}  // namespace crownsph
