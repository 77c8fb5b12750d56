#pragma once
// The 2D cubic-spline kernel of MODEL.md section 2 (with the corrected (2 - q)^3/6 branch).
#include <cmath>
#include <numbers>

namespace crownsph {

class CubicSpline {
 public:
  explicit CubicSpline(double h)
      : h_(h), inv_h_(1.0 / h), norm_(15.0 / (7.0 * std::numbers::pi * h * h)) {}

  double h() const { return h_; }
  double support() const { return 2.0 * h_; }

  // W(r) for r = |r_ij| >= 0.
  double w(double r) const {
    const double q = r * inv_h_;
    if (q < 1.0) return norm_ * (2.0 / 3.0 - q * q + 0.5 * q * q * q);
    if (q < 2.0) {
      const double t = 2.0 - q;
      return norm_ * t * t * t / 6.0;
    }
    return 0.0;
  }

  // W(r) and F(r) together, sharing q (the neighbour build needs both for every pair).
  void w_and_f(double r, double& w, double& f) const {
    const double q = r * inv_h_;
    if (q < 1.0) {
      w = norm_ * (2.0 / 3.0 - q * q + 0.5 * q * q * q);
      f = norm_ * (-2.0 + 1.5 * q) * inv_h_ * inv_h_;
    } else if (q < 2.0) {
      const double t = 2.0 - q;
      w = norm_ * t * t * t / 6.0;
      f = -0.5 * norm_ * t * t * inv_h_ / r;
    } else {
      w = f = 0.0;
    }
  }

  // F(r) = (dW/dr)/r, so that grad_i W_ij = F(|r_ij|) * r_ij. Finite at r -> 0 (F -> -2 norm/h^2).
  double f(double r) const {
    const double q = r * inv_h_;
    double dwdq;
    if (q < 1.0) {
      // dW/dq / q = norm (-2 + 1.5 q): no division by a small q.
      return norm_ * (-2.0 + 1.5 * q) * inv_h_ * inv_h_;
    }
    if (q < 2.0) {
      const double t = 2.0 - q;
      dwdq = -0.5 * norm_ * t * t;
      return dwdq * inv_h_ / r;
    }
    return 0.0;
  }

 private:
  double h_, inv_h_, norm_;
};

}  // namespace crownsph
