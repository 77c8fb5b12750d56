// The Jacobian's spectrum (Arnoldi against the dense matrix), its growing modes, and the stable
// steps it predicts.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "crownsph/analysis/spectrum.hpp"
#include "crownsph/integrators/erk_tables.hpp"
#include "crownsph/rhs/rhs.hpp"
#include "crownsph/rhs/semidiscretisation.hpp"
#include "crownsph/run/simulation.hpp"
#include "run_case.hpp"

using namespace crownsph;
using crownsph::testing::case_path;
using crownsph::testing::run_case;

namespace {

// A scene's right-hand side f at its initial state y, for the spectra below (in place: f holds
// this, and rhs the layout).
struct AtStart {
  explicit AtStart(const Scene& s)
      : L(make_layout(s)),
        rhs(s, L),
        y(rhs.state_size()),
        pb(semidiscretisation(s, L, rhs)),
        f([this](const double* a, double* b) { pb.rhs(0.0, a, b); }) {
    pack_initial_state(L.fluid, y.data());
  }
  AtStart(const AtStart&) = delete;
  AtStart& operator=(const AtStart&) = delete;
  const Layout L;
  RightHandSide rhs;
  std::vector<double> y;
  OdeProblem pb;
  const Rhs f;
};

}  // namespace

TEST(Spectrum, ArnoldiFindsTheDenseJacobiansLargestEigenvalues) {
  // The elliptical drop at d0 = 0.2 (80 particles, 400 unknowns), every term of its scene on:
  // the dense Jacobian (400 columns by central differences) and Eigen's full eigensolver
  // against Arnoldi's 8 eigenvalues of largest magnitude from the same products. Arnoldi
  // converges to 1e-8 relative; the products' finite-difference error (relative perturbation
  // 1e-6, central) is far smaller, so 1e-6 of the spectral radius is a clear bound.
  const Scene s = load_scene(std::string(CROWNSPH_SOURCE_DIR) + "/cases/elliptical_drop.toml",
                             {"resolution.d0=0.2", "physics.mls=false"});
  AtStart a(s);
  const Spectrum dense = dense_jacobian_spectrum(a.f, a.y, a.pb.scale);
  const Spectrum arnoldi = jacobian_spectrum(a.f, a.y, a.pb.scale, 8, 30);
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

// The pair tension's stiffest mode and its step bound, kStep (pair_tension.cpp) times
// MODEL.md's k sqrt(rho h^3 / (2 pi sigma)) at k = 0.25: cases/laplace_disc.toml at d0 = 200 um
// (80 particles), relaxed for 5 ms (the lattice's staircase puts particles on the normal
// threshold, where f jumps), then sigma 1e4 times water's, so that capillarity, not sound, sets
// the spectrum's radius (sigma / h = 2.4 MPa against rho c^2 = 0.4 MPa). The bound must keep pc's
// growth over 10 ms under 1e4 on these eigenvalues (crownsph spectrum --horizon's test).
static void expect_stiffest_mode_within_bound(double measured, double step_factor) {
  const std::vector<std::string> sets{"resolution.d0=2e-4"};
  auto relax = sets;
  relax.push_back("output.end_time=0.005");
  const auto c = run_case("laplace_disc", relax);
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  auto stiff = sets;
  stiff.push_back("fluid.sigma=728");
  const Scene s = load_scene(case_path("laplace_disc"), stiff);
  const Layout L = make_layout(s);
  RightHandSide rhs(s, L);
  std::vector<double> y(rhs.state_size());
  fluid_state_from_frame(c.frames.back(), L, c.dir, y.data());
  OdeProblem pb = semidiscretisation(s, L, rhs);
  const Rhs f = [&](const double* a, double* b) { pb.rhs(c.frames.back().time, a, b); };
  const Spectrum sp = jacobian_spectrum(f, y, pb.scale, 8, 40);
  ASSERT_TRUE(sp.converged);
  const double h = s.derived.h, rho = s.fluid.rho0, sigma = s.fluid.sigma;
  const double radius = std::abs(sp.eigenvalues.front()) / std::sqrt(sigma / (rho * h * h * h));
  // Capillary, not acoustic (c/h is a tenth of this radius); within 30 % of the measured.
  std::printf("|lambda|max = %.3f sqrt(sigma / (rho h^3))\n", radius);
  EXPECT_NEAR(radius, measured, 0.3 * measured);
  const double bound =
      step_factor * 0.25 * std::sqrt(rho * h * h * h / (2 * std::numbers::pi * sigma));
  std::vector<double> ydot(y.size());
  f(y.data(), ydot.data());  // stable_dt is the bound at the last evaluation's state
  // The capillary bound binds here (the acoustic one is 15-19 times as large): crownsph's own
  // bound at this state must be the form's.
  EXPECT_NEAR(pb.stable_dt() / bound, 1.0, 1e-9);
  const double stable =
      largest_stable_step(stability_polynomial(pc_table()), sp.eigenvalues, 0.01, 1e4);
  std::printf("pc stable to %.3g s; the pairwise bound %.3g s\n", stable, bound);
  EXPECT_GT(stable, bound);
}

TEST(Spectrum, PairwiseTensionsStiffestModeIsWithinItsStepBound) {
  // The tension in the outer row: 4.09 sqrt(sigma / (rho h^3)) here, 4.95 at d0 = 100 um
  // (docs/integrators.md, "The capillary bound"); kStep = 0.39, |lambda| dt = 0.19.
  expect_stiffest_mode_within_bound(4.09, 0.39);
}

TEST(Spectrum, GrowingModesOfAKnownLinearSystem) {
  // y' = A y on two "particles" of five unknowns each (unknown k of particle i at k n + i): one
  // unstable real mode on particle 1's third unknown (rate 3/s), one unstable pair 2 +- 5i that
  // couples particle 0's and particle 1's first unknowns equally, the rest decaying. Exact
  // eigenvectors: the real mode's weight all on its unknown (participation 1), the pair's half
  // on each particle (participation 2). The products are exact for a linear f, so 1e-9.
  const std::size_t n = 2, size = 5 * n;
  Eigen::MatrixXd A = -Eigen::MatrixXd::Identity(size, size);
  A(2 * n + 1, 2 * n + 1) = 3.0;
  A(0, 0) = A(1, 1) = 2.0;
  A(0, 1) = 5.0;
  A(1, 0) = -5.0;
  const Rhs f = [&](const double* y, double* yd) {
    Eigen::Map<Eigen::VectorXd>(yd, size) = A * Eigen::Map<const Eigen::VectorXd>(y, size);
  };
  const std::vector<double> y(size, 0.0), scale(size, 1.0);
  const Spectrum s = dense_jacobian_spectrum(f, y, scale, true);
  ASSERT_TRUE(s.converged);
  ASSERT_EQ(s.growing.size(), 3u);
  EXPECT_NEAR(s.growing[0].lambda.real(), 3.0, 1e-9);
  EXPECT_NEAR(s.growing[0].weight[2 * n + 1], 1.0, 1e-9);
  EXPECT_NEAR(participation(s.growing[0].weight, 5), 1.0, 1e-9);
  for (int k : {1, 2}) {
    EXPECT_NEAR(s.growing[k].lambda.real(), 2.0, 1e-9);
    EXPECT_NEAR(std::abs(s.growing[k].lambda.imag()), 5.0, 1e-9);
    EXPECT_NEAR(s.growing[k].weight[0], 0.5, 1e-9);
    EXPECT_NEAR(participation(s.growing[k].weight, 5), 2.0, 1e-9);
  }
}

TEST(Spectrum, ADiscAtRestWithoutTensionHasNoGrowingMode) {
  // The disc of cases/laplace_disc.toml at d0 = 0.2 mm (96 particles) on its lattice at rest,
  // surface tension off: every particle at rho0, so p = 0 and u = 0, an equilibrium that the
  // discretisation must keep (viscosity and the artificial viscosity only damp). A growing mode
  // here would be a spurious instability of the bulk scheme, or a floor (kGrowingFloor) below the
  // finite differences' error.
  const Scene s = load_scene(case_path("laplace_disc"),
                             {"resolution.d0=2e-4", "physics.surface_tension=false"});
  AtStart a(s);
  const Spectrum sp = dense_jacobian_spectrum(a.f, a.y, a.pb.scale, true);
  ASSERT_TRUE(sp.converged);
  EXPECT_GT(a.L.fluid.size(), 50u);
  EXPECT_TRUE(sp.growing.empty()) << sp.growing.size() << " growing, the fastest at "
                                  << sp.growing.front().lambda;
}
