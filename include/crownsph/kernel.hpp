#pragma once
// The 2D cubic-spline kernel of MODEL.md section 2 (with the corrected (2 - q)^3/6 branch).
#include <algorithm>
#include <cmath>
#include <cstddef>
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

  // The same spline normalised on a line, for a signed distance t: its integral over t is 1
  // (the surface delta of surface_tension.cpp weighs neighbours along a surface with it).
  double w_line(double t) const { return w(std::abs(t)) * (7.0 * std::numbers::pi * h_ / 15.0); }

  // W(r) and F(r), the values of w() and f(), for n pairs at once, from r^2 < (2h)^2 passed in w
  // (overwritten with W). The constants are copied to locals (the arrays cannot alias them then)
  // and the loop has no data-dependent branch (both pieces are computed and one is selected: the q
  // < 1 test is a coin toss that a branch predictor loses), so that the compiler vectorises it,
  // square root and division included (with -fno-math-errno; docs/performance.md). Vector and
  // scalar iterations do the same IEEE operations, so a pair's values do not depend on where its
  // slot lies.
  void w_and_f_inside(double* w, double* f, std::size_t n) const {
    const double inv_h = inv_h_, h = h_, norm = norm_, norm6 = norm6_, f_in = f_in_, f_out = f_out_;
#pragma omp simd
    for (std::size_t k = 0; k < n; ++k) {
      const double r = std::sqrt(w[k]), q = r * inv_h, t = 2.0 - q;
      const double wi = norm * (2.0 / 3.0 - q * q + 0.5 * q * q * q), wo = norm6 * t * t * t;
      const double fi = f_in * (-2.0 + 1.5 * q), fo = f_out * t * t / std::max(r, h);
      w[k] = q < 1.0 ? wi : wo;
      f[k] = q < 1.0 ? fi : fo;
    }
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
  double w_in(double q) const {
    return norm_ * (2.0 / 3.0 - q * q + 0.5 * q * q * q);
  }
  double w_out(double t) const {
    return norm6_ * t * t * t;
  }
  // dW/dq / q = norm (-2 + 1.5 q) / h^2: no division by a small q.
  double f_in(double q) const {
    return f_in_ * (-2.0 + 1.5 * q);
  }
  double f_out(double t, double r) const {
    return f_out_ * t * t / r;
  }

  double h_, inv_h_, norm_;
  double norm6_;  // norm / 6
  double f_in_;   // norm / h^2: F = f_in (1.5 q - 2) for q < 1
  double f_out_;  // -norm / (2 h): F = f_out (2 - q)^2 / r for 1 <= q < 2
};

}  // namespace crownsph
