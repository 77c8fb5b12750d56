// The Jacobian's spectrum (Arnoldi against the dense matrix) and the stable steps it predicts.
#include <gtest/gtest.h>

#include <cmath>

#include "crownsph/analysis/spectrum.hpp"
#include "crownsph/integrators/erk_tables.hpp"
#include "crownsph/rhs.hpp"
#include "crownsph/semidiscretisation.hpp"

using namespace crownsph;

TEST(Spectrum, ArnoldiFindsTheDenseJacobiansLargestEigenvalues) {
  // The elliptical drop at d0 = 0.2 (80 particles, 400 unknowns), every term of its scene on:
  // the dense Jacobian (400 columns by central differences) and Eigen's full eigensolver
  // against Arnoldi's 8 eigenvalues of largest magnitude from the same products. Arnoldi
  // converges to 1e-8 relative; the products' finite-difference error (relative perturbation
  // 1e-6, central) is far smaller, so 1e-6 of the spectral radius is a clear bound.
  const Scene s = load_scene(std::string(CROWNSPH_SOURCE_DIR) + "/cases/elliptical_drop.toml",
                             {"resolution.d0=0.2", "physics.mls=false"});
  const Layout L = make_layout(s);
  RightHandSide rhs(s, L);
  std::vector<double> y(rhs.state_size());
  pack_initial_state(L.fluid, y.data());
  OdeProblem pb = semidiscretisation(s, L, rhs);
  const Rhs f = [&](const double* a, double* b) { pb.rhs(0.0, a, b); };
  const Spectrum dense = dense_jacobian_spectrum(f, y, pb.scale);
  const Spectrum arnoldi = jacobian_spectrum(f, y, pb.scale, 8, 30);
  ASSERT_TRUE(dense.converged);
  ASSERT_TRUE(arnoldi.converged);
  const double radius = std::abs(dense.eigenvalues.front());
  ASSERT_GT(radius, 0);
  for (const auto& l : arnoldi.eigenvalues) {
    double nearest = INFINITY;
    for (const auto& m : dense.eigenvalues) nearest = std::min(nearest, std::abs(l - m));
    EXPECT_LT(nearest / radius, 1e-6) << l;
  }
  EXPECT_NEAR(std::abs(arnoldi.eigenvalues.front()), radius, 1e-6 * radius);
  EXPECT_LT(arnoldi.evaluations, dense.evaluations);
}

TEST(Spectrum, LargestStableStepOfKnownCases) {
  const auto pc = stability_polynomial(pc_table());
  // Real eigenvalue -100/s: pc (R = 1 + z + z^2/2) is stable up to z = -2, dt = 0.02 s.
  EXPECT_NEAR(largest_stable_step(pc, {{-100.0, 0.0}}), 0.02, 1e-12);
  // The limit is set by the most restrictive eigenvalue; a zero eigenvalue imposes nothing.
  EXPECT_NEAR(largest_stable_step(pc, {{-100.0, 0.0}, {-10.0, 0.0}, {0.0, 0.0}}), 0.02, 1e-12);
  // RK4 (Zonneveld's R) on an imaginary pair +-1000i: dt = 2 sqrt 2 / 1000; a right-half-plane
  // eigenvalue 5 + 1000i counts as 1000i.
  const auto rk4 = stability_polynomial(erk_table("ZONNEVELD_5_3_4"));
  EXPECT_NEAR(largest_stable_step(rk4, {{0.0, 1000.0}, {0.0, -1000.0}}), 2 * std::sqrt(2.0) / 1000,
              1e-12);
  EXPECT_NEAR(largest_stable_step(rk4, {{5.0, 1000.0}}), 2 * std::sqrt(2.0) / 1000, 1e-12);
  // Over a finite horizon a slightly unstable step is allowed: pc on 1000i, where
  // |R(i y)| = sqrt(1 + y^4/4). With T = 0.01 s and growth e: (T/dt) ln|R| = 1 at
  // dt = 0.01/N where N ln sqrt(1 + (1000 dt)^4/4) = 1; solved here by bisection on dt.
  const double T = 0.01, dt = largest_stable_step(pc, {{0.0, 1000.0}}, T, std::exp(1.0));
  const double y = 1000 * dt;
  EXPECT_NEAR((T / dt) * 0.5 * std::log(1 + y * y * y * y / 4), 1.0, 1e-6);
  EXPECT_GT(dt, largest_stable_step(pc, {{0.0, 1000.0}}));
}
