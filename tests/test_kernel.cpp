// The cubic spline of MODEL.md section 2: normalisation, gradient, continuity, support.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "crownsph/kernel.hpp"

using crownsph::CubicSpline;

TEST(Kernel, IntegratesToOneInTwoDimensions) {
  // int_0^{2h} W(r) 2 pi r dr = 1. Simpson's rule on 4000 intervals of a piecewise cubic is
  // exact up to ~1e-12 apart from the kink at q = 1, which lies on a node.
  const CubicSpline k(0.3);
  const int n = 4000;
  const double a = 0, b = k.support(), dr = (b - a) / n;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    const double r = a + i * dr, wgt = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    s += wgt * k.w(r) * 2 * M_PI * r;
  }
  EXPECT_NEAR(s * dr / 3, 1.0, 1e-10);
}

TEST(Kernel, LineKernelIntegratesToOne) {
  // The midpoint rule over [-2h, 2h] with 4000 cells integrates the piecewise cubic to ~1e-7.
  const CubicSpline k(0.3);
  double sum = 0;
  const int n = 4000;
  const double dt = 4 * k.h() / n;
  for (int i = 0; i < n; ++i) sum += k.w_line(-2 * k.h() + (i + 0.5) * dt) * dt;
  EXPECT_NEAR(sum, 1.0, 1e-6);
}

TEST(Kernel, GradientMatchesFiniteDifference) {
  const CubicSpline k(1.0);
  for (double r : {0.1, 0.5, 0.99, 1.01, 1.5, 1.9}) {
    const double e = 1e-6, fd = (k.w(r + e) - k.w(r - e)) / (2 * e);
    EXPECT_NEAR(k.f(r) * r, fd, 1e-8) << "r = " << r;  // F = (dW/dr)/r
  }
}

TEST(Kernel, ContinuousAtQOneAndZeroAtSupport) {
  const CubicSpline k(1.0);
  EXPECT_NEAR(k.w(1.0 - 1e-12), k.w(1.0 + 1e-12), 1e-10);  // the corrected (2-q)^3/6 branch
  EXPECT_NEAR(k.f(1.0 - 1e-12), k.f(1.0 + 1e-12), 1e-10);
  EXPECT_EQ(k.w(2.0), 0.0);
  EXPECT_EQ(k.f(2.0), 0.0);
  EXPECT_NEAR(k.w(2.0 - 1e-4), 0.0, 1e-12);
}

TEST(Kernel, BranchFreeFormMatchesThePiecewiseOne) {
  // The neighbour build's w_and_f_inside evaluates both pieces and selects one; it must give
  // w() and f() on the whole support, r = 0 and both sides of q = 1 included. Same operations
  // in the same order, so equal to a few ulp (FMA contraction may differ between the two).
  const CubicSpline k(0.7);
  constexpr int n = 2000;
  std::vector<double> w(n), f(n);
  for (int s = 0; s < n; ++s) w[s] = std::pow(k.support() * s / n, 2);
  k.w_and_f_inside(w.data(), f.data(), n);
  for (int s = 0; s < n; ++s) {
    const double r = k.support() * s / n;
    EXPECT_DOUBLE_EQ(w[s], k.w(r)) << "r = " << r;
    EXPECT_DOUBLE_EQ(f[s], k.f(r)) << "r = " << r;
  }
}

TEST(Kernel, BlockValuesDoNotDependOnTheSlot) {
  // The block loop is vectorised: a pair may fall in a vector iteration or in the scalar
  // remainder depending on where its list starts (which depends on the thread count). Both
  // must give the same bits, or the right-hand side would depend on the number of threads.
  const CubicSpline k(0.013);
  constexpr int n = 37;
  std::vector<double> r2(n);
  for (int s = 0; s < n; ++s) r2[s] = std::pow(k.support() * (s + 0.31) / (n + 1), 2);
  std::vector<double> w0 = r2, f0(n);
  k.w_and_f_inside(w0.data(), f0.data(), n);
  for (int offset = 1; offset < 9; ++offset)
    for (int len : {1, 3, 7, 8, 9, 17, n - offset}) {
      std::vector<double> w(n + offset, 0.0), f(n + offset, 0.0);
      std::copy(r2.begin(), r2.begin() + len, w.begin() + offset);
      k.w_and_f_inside(w.data() + offset, f.data() + offset, static_cast<std::size_t>(len));
      for (int s = 0; s < len; ++s) {
        EXPECT_EQ(w[offset + s], w0[s]) << "offset " << offset << ", length " << len;
        EXPECT_EQ(f[offset + s], f0[s]) << "offset " << offset << ", length " << len;
      }
    }
}
