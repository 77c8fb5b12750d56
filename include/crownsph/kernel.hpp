#pragma once
// The 2D cubic-spline kernel of MODEL.md section 2 (with the corrected (2 - q)^3/6 branch).
#include <algorithm>
#include <cmath>
#include <numbers>

namespace crownsph {

class CubicSpline {
 public:
  explicit CubicSpline(double h)
      : h_(h),
        inv_h_(1.0 / h),
        norm_(15.0 / (7.0 * std::numbers::pi * h * h)),
        norm6_(norm_ / 6.0),
        f_in_(norm_ * inv_h_ * inv_h_),
        f_out_(-0.5 * norm_ * inv_h_) {}

  double h() const { return h_; }
  double support() const { return 2.0 * h_; }

  // W(r) for r = |r_ij| >= 0.
  double w(double r) const {
    const double q = r * inv_h_;
    if (q < 1.0) return w_in(q);
    if (q < 2.0) return w_out(2.0 - q);
    return 0.0;
  }

  // W(r) and F(r) together for 0 <= r < 2h, the same values as w() and f(), without a branch:
  // both pieces are computed and one is selected (in the neighbour build the q < 1 test is a
  // coin toss that a branch predictor loses; measured faster, docs/performance.md).
  void w_and_f_inside(double r, double& w, double& f) const {
    const double q = r * inv_h_, t = 2.0 - q;
    const double wi = w_in(q), wo = w_out(t), fi = f_in(q);
    const double fo = f_out(t, std::max(r, h_));  // r >= h where it is selected
    w = q < 1.0 ? wi : wo;
    f = q < 1.0 ? fi : fo;
  }

  // F(r) = (dW/dr)/r, so that grad_i W_ij = F(|r_ij|) * r_ij. Finite at r -> 0 (F -> -2 norm/h^2).
  double f(double r) const {
    const double q = r * inv_h_;
    if (q < 1.0) return f_in(q);
    if (q < 2.0) return f_out(2.0 - q, r);
    return 0.0;
  }

 private:
  // The two pieces, q = r/h, t = 2 - q. Constants precomputed: no division but F's by r.
  double w_in(double q) const { return norm_ * (2.0 / 3.0 - q * q + 0.5 * q * q * q); }
  double w_out(double t) const { return norm6_ * t * t * t; }
  // dW/dq / q = norm (-2 + 1.5 q) / h^2: no division by a small q.
  double f_in(double q) const { return f_in_ * (-2.0 + 1.5 * q); }
  double f_out(double t, double r) const { return f_out_ * t * t / r; }

  double h_, inv_h_, norm_;
  double norm6_;  // norm / 6
  double f_in_;   // norm / h^2: F = f_in (1.5 q - 2) for q < 1
  double f_out_;  // -norm / (2 h): F = f_out (2 - q)^2 / r for 1 <= q < 2
};

}  // namespace crownsph
