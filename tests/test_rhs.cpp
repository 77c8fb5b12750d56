// The right-hand side: conservation, switched-off terms, thread independence, symmetry plane.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "crownsph/kernel/kernel.hpp"
#include "crownsph/layout/layout.hpp"
#include "crownsph/rhs/rhs.hpp"
#include "crownsph/scene/scene.hpp"
#include "crownsph/terms/surface/pair_lambda.hpp"
#include "crownsph/walls/walls.hpp"

using namespace crownsph;

namespace {

const std::string kFreeDrop = R"([fluid]
rho0 = 1000.0
mu = 0.05
sigma = 0.07
c = 20.0
[drop]
diameter = 0.004
center = [0.0, 0.0]
velocity = [0.0, 0.0]
[domain]
x_min = -0.01
x_max = 0.01
y_min = -0.01
y_max = 0.01
[resolution]
d0 = 2e-4
[physics]
gravity = false
[output]
end_time = 1e-3
)";

// A drop over a film in a tank, without the domain's x range and walls (the tests add them).
const std::string kImpactBase = R"([fluid]
rho0 = 1200.0
mu = 0.022
sigma = 0.0652
c = 100.0
[drop]
diameter = 3e-3
speed = 5.0
[film]
thickness = 1.2e-3
[resolution]
d0 = 2e-4
[output]
end_time = 1e-3
[domain]
x_max = 0.006
y_max = 0.01
)";

// A block of liquid on a bottom wall, pressure only (the wall-tension tests).
const std::string kTensionBlock = R"([fluid]
rho0 = 1000.0
mu = 0.0
c = 20.0
[[block]]
corner = [0.0, 0.0]
size = [0.02, 0.01]
hydrostatic = false
[domain]
x_min = 0.0
x_max = 0.02
y_max = 0.02
walls = ["bottom"]
[resolution]
d0 = 5e-4
[physics]
gravity = false
surface_tension = false
xsph = false
alpha_pi = 0.0
beta_pi = 0.0
[output]
end_time = 1e-3
)";

// The set-up most tests here share: a scene, its layout, its right-hand side, its initial state y
// and room for the rates (RightHandSide keeps references to the scene and the layout).
struct Prepared {
  Scene s;
  Layout L;
  RightHandSide f;
  std::size_t n;  // fluid particles
  std::vector<double> y, ydot;
  explicit Prepared(Scene scene)
      : s(std::move(scene)),
        L(make_layout(s)),
        f(s, L),
        n(L.fluid.size()),
        y(f.state_size()),
        ydot(f.state_size()) {
    pack_initial_state(L.fluid, y.data());
  }
  Prepared(const std::string& text, const std::string& name,
           const std::vector<std::string>& sets = {})
      : Prepared(load_scene_text(text, name, sets)) {}
  const std::vector<double>& evaluate() {
    f.evaluate(0, y.data(), ydot.data());
    return ydot;
  }
};

// A disordered state: lattice positions jittered by 0.25 d0, random velocities and densities.
std::vector<double> disordered_state(const Layout& L, unsigned seed) {
  const std::size_t n = L.fluid.size();
  std::vector<double> y(5 * n);
  pack_initial_state(L.fluid, y.data());
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  for (std::size_t i = 0; i < n; ++i) {
    y[i] += 0.25 * L.d0 * U(rng);
    y[n + i] += 0.25 * L.d0 * U(rng);
    y[2 * n + i] = 0.5 * U(rng);
    y[3 * n + i] = 0.5 * U(rng);
    y[4 * n + i] *= 1.0 + 0.01 * U(rng);
  }
  return y;
}

// |sum_i m_i du_i/dt| / sum_i m_i |du_i/dt| (x and y) of one evaluation at a disordered state of
// the free drop with these overrides: 0 to rounding when every force is a pair force.
std::pair<double, double> momentum_imbalance(const std::vector<std::string>& sets, unsigned seed) {
  const Scene s = load_scene_text(kFreeDrop, "drop.toml", sets);
  const Layout L = make_layout(s);
  RightHandSide f(s, L);
  EXPECT_TRUE(s.term_on("viscosity") && s.term_on("surface_tension") &&
              s.term_on("artificial_viscosity"));
  const std::size_t n = L.fluid.size();
  const auto y = disordered_state(L, seed);
  std::vector<double> yd(5 * n);
  f.evaluate(0, y.data(), yd.data());
  double px = 0, py = 0, scale = 0;
  for (std::size_t i = 0; i < n; ++i) {
    px += yd[2 * n + i];
    py += yd[3 * n + i];
    scale += std::hypot(yd[2 * n + i], yd[3 * n + i]);
  }
  EXPECT_GT(scale, 0);
  return {std::abs(px) / scale, std::abs(py) / scale};
}

}  // namespace

TEST(Rhs, ConservesMomentumWithEveryTermOn) {
  // Without walls and gravity each pairwise force is antisymmetric (grad_j W_ji = -grad_i W_ij),
  // so sum_i m_i du_i/dt vanishes to rounding: |sum m a| / sum m |a| ~ 1e-16 * sqrt(N).
  const auto [x, y] = momentum_imbalance({}, 1);
  EXPECT_LT(x, 1e-13);
  EXPECT_LT(y, 1e-13);
}

// A scene's initial state and f there (one evaluation).
struct FirstEvaluation {
  std::size_t n;  // fluid particles
  double mass;    // of each [kg/m]
  std::vector<double> y, ydot;
};
static FirstEvaluation first_evaluation(const Scene& s) {
  Prepared p(s);
  p.evaluate();
  return {p.n, p.L.fluid.mass, p.y, p.ydot};
}

// A free flat sheet `rows` lattice rows thick and 3 mm long, half of it beside a symmetry plane.
// The only force on the half-sheet is the other half's pull across the plane: its x-momentum
// changes at minus the sheet's tension, 2 sigma if each face carries sigma.
static double half_sheet_tension(int rows, const std::string& form) {
  const double d0 = 5e-5, e = rows * d0;
  const std::string text = R"([fluid]
rho0 = 1000.0
mu = 1.0e-3
sigma = 0.0728
c = 30.0
[[block]]
corner = [0.0, )" + std::to_string(-e / 2) +
                           R"(]
size = [3.0e-3, )" + std::to_string(e) +
                           R"(]
hydrostatic = false
[domain]
symmetry_plane = true
x_min = 0.0
x_max = 5.0e-3
y_min = -1.0e-3
y_max = 1.0e-3
[resolution]
d0 = 5.0e-5
[physics]
gravity = false
surface_form = ")" + form + R"("
[output]
end_time = 1e-3
)";
  const FirstEvaluation f = first_evaluation(load_scene_text(text, "sheet.toml"));
  double px = 0;
  for (std::size_t i = 0; i < f.n; ++i) px += f.mass * f.ydot[2 * f.n + i];
  return -px / (2 * 0.0728);
}

TEST(Rhs, PairwiseSheetCarriesTheSameTensionAtEveryThickness) {
  // The interface delta integrates to the same constant across every face, whatever the sheet's
  // thickness or the width of its band, so the pairs of a sheet 10 rows thick (6.7 h, faces whose
  // bands do not overlap), 6 and 4 rows carry the same tension at the first evaluation. k is set
  // so that the pairs and the band's pressures together carry sigma; before any pressure answers,
  // the pairs alone carry more (measured 1.0452 x 2 sigma at all three). Bounds: 1e-3 between the
  // thicknesses (the earlier |n| share lost 6 % at 4 rows); the pairs' excess within 10 %, since the
  // pressures take it back (tests/test_validation.cpp, PairwiseSheetPullsWithTwiceSigma).
  const double t10 = half_sheet_tension(10, "pairwise");
  std::printf("pairs' tension / (2 sigma): %.4f, %.4f, %.4f at 10, 6, 4 rows\n", t10,
              half_sheet_tension(6, "pairwise"), half_sheet_tension(4, "pairwise"));
  EXPECT_NEAR(half_sheet_tension(6, "pairwise"), t10, 1e-3);
  EXPECT_NEAR(half_sheet_tension(4, "pairwise"), t10, 1e-3);
  EXPECT_GT(t10, 1.0);
  EXPECT_LT(t10, 1.1);
}

TEST(Rhs, PaperStressCarriesAFifthOfTheTension) {
  // The stress (7) as MODEL.md writes it, on a free surface: the colour's gradient integrates to
  // 0.23 of the jump a two-phase interface would have (docs/model.md), so a sheet carries about a
  // fifth of 2 sigma at 6 rows, and a disc of liquid at rest (R = 2 mm = 10 d0,
  // the free drop above) is pulled in with 0.21 of the Laplace force 2 pi sigma (the curvature
  // force sigma / R over the circumference), sum_i m_i a_i . r^_i at the first evaluation.
  EXPECT_LT(half_sheet_tension(6, "stress"), 0.25);
  const FirstEvaluation e = first_evaluation(load_scene_text(
      kFreeDrop, "drop.toml", {"fluid.mu=0", "physics.artificial_viscosity=false"}));
  const std::size_t n = e.n;
  double fr = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = std::hypot(e.y[i], e.y[n + i]);
    if (r > 0) fr += e.mass * (e.ydot[2 * n + i] * e.y[i] + e.ydot[3 * n + i] * e.y[n + i]) / r;
  }
  EXPECT_NEAR(-fr / (2 * std::numbers::pi * 0.07), 0.21, 0.02);  // kFreeDrop's sigma
}

TEST(Rhs, PairwiseSurfaceTensionConservesMomentumAndAngularMomentum) {
  // surface_form = "pairwise" is a central force of each pair, equal and opposite: with every
  // term on, the momentum balance of ConservesMomentumWithEveryTermOn holds to rounding; and with
  // only the central forces (pressure and this one: no viscosity), so does the angular momentum,
  // |sum m r x a| / sum m |r| |a| (measured 1.2e-17). The stress form's pair forces are not
  // central (measured 2.7e-6 here), so this check fails it.
  const auto [x, y] = momentum_imbalance({"physics.surface_form=pairwise"}, 3);
  EXPECT_LT(x, 1e-13);
  EXPECT_LT(y, 1e-13);
  auto torque = [](const std::string& form) {
    const Scene s = load_scene_text(kFreeDrop, "drop.toml",
                                    {"physics.surface_form=" + form, "physics.viscosity=false",
                                     "physics.artificial_viscosity=false"});
    const Layout L = make_layout(s);
    RightHandSide f(s, L);
    const std::size_t n = L.fluid.size();
    const auto y = disordered_state(L, 4);
    std::vector<double> yd(5 * n);
    f.evaluate(0, y.data(), yd.data());
    double lz = 0, scale = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double ax = yd[2 * n + i], ay = yd[3 * n + i];
      lz += y[i] * ay - y[n + i] * ax;
      scale += std::hypot(y[i], y[n + i]) * std::hypot(ax, ay);
    }
    return std::abs(lz) / scale;
  };
  const double pairwise = torque("pairwise"), stress = torque("stress");
  std::printf("angular momentum imbalance: pairwise %.2e, stress %.2e\n", pairwise, stress);
  EXPECT_LT(pairwise, 1e-13);
  EXPECT_GT(stress, 1e-6);
}

// The pull of the pairwise form on the lattice disc of the free drop (R = 10 d0, a staircase) at
// the first evaluation, before the pressure answers, over 2 pi times the tension a flat 10-row
// sheet carries per face then.
static double pairwise_disc_pull_over_flat() {
  const FirstEvaluation e = first_evaluation(
      load_scene_text(kFreeDrop, "drop.toml",
                      {"physics.surface_form=pairwise", "fluid.mu=0",
                       "physics.artificial_viscosity=false"}));
  const std::size_t n = e.n;
  double fr = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = std::hypot(e.y[i], e.y[n + i]);
    if (r > 0) fr += e.mass * (e.ydot[2 * n + i] * e.y[i] + e.ydot[3 * n + i] * e.y[n + i]) / r;
  }
  const double pull = -fr / (2 * std::numbers::pi * 0.07);  // kFreeDrop's sigma
  const double flat = half_sheet_tension(10, "pairwise");
  std::printf("disc pull %.4f sigma, flat face %.4f sigma: ratio %.4f\n", pull, flat, pull / flat);
  return pull / flat;
}

TEST(Rhs, PairLambdaStaysWithinItsClipWhereTauCrossesZero) {
  // lambda_i = a_i / tau_i within [lo, hi]. The values are those of the particle whose pairs
  // kicked nine particles by up to 42 m/s in one step of paper_case1_st (the pair tension)
  // "deficiency" at 6.62 ms: lo, hi = 0.5, 1.5 lambda_flat, a_i < 0 (its core's virial), and
  // tau_i falling from 1.3e-5 through 0 to -4.5e-6 over three evaluations; at -1.76e-8 the form
  // as first shipped gave a / tau = 9.7e5.
  const double flat = 0.54497, lo = 0.5 * flat, hi = 1.5 * flat;
  EXPECT_EQ(pair_lambda_clipped(-1.7069e-2, -1.7634e-8, lo, hi), lo);
  for (const double a : {-1.7e-2, -1e-9, 0.0, 1e-9, 1.7e-2, 0.4}) {
    for (double tau = -1e-3; tau <= 1e-3; tau += 1.37e-6) {
      const double l = pair_lambda_clipped(a, tau, lo, hi);
      ASSERT_GE(l, lo) << "a " << a << " tau " << tau;
      ASSERT_LE(l, hi) << "a " << a << " tau " << tau;
      if (tau > 0) {
        ASSERT_DOUBLE_EQ(l, std::clamp(a / tau, lo, hi)) << "a " << a << " tau " << tau;
      }
    }
    // Continuous where tau crosses 0: the limit from above, a / tau -> -inf or +inf.
    EXPECT_EQ(pair_lambda_clipped(a, 1e-300, lo, hi), pair_lambda_clipped(a, -1e-300, lo, hi));
    EXPECT_EQ(pair_lambda_clipped(a, 0.0, lo, hi), a > 0 ? hi : lo);
  }
}

TEST(Rhs, PairwiseTensionIsTheSameOnACurvedLatticeSurface) {
  // A string under a uniform tension T pulls a circle in with 2 pi T, whatever its radius, so the
  // ratio is 1 if a curved, stepped surface carries the flat face's tension. The renormalisation
  // lambda_i makes it so: measured 1.011; without it the attraction's profile is sampled at other
  // distances on a stepped face than on a flat one (1.13 at R = 22.6 d0). Bound 4 %: the issue
  // asks for the Laplace pressure within 3 % at R/d0 = 22.6, and this disc is half as fine.
  EXPECT_NEAR(pairwise_disc_pull_over_flat(), 1.0, 0.04);
}

TEST(Rhs, SwitchedOffTermsDoNotRun) {
  const std::vector<std::string> off{"physics.surface_tension=false", "physics.viscosity=false"};
  for (bool on : {true, false}) {
    Prepared p(kFreeDrop, "drop.toml", on ? std::vector<std::string>{} : off);
    p.evaluate();
    p.evaluate();
    const PassStats& st = p.f.stats();
    EXPECT_EQ(st.runs_of("forces"), 2);
    EXPECT_EQ(st.runs_of("surface_tension"), on ? 2 : 0);
    EXPECT_EQ(st.runs_of("viscosity"), on ? 2 : 0);
    EXPECT_EQ(st.runs_of("walls"), 0);  // no walls in this scene
    // A term that is off is not made: no pass of it, and none of its arrays.
    EXPECT_EQ(p.f.particles().field_names().empty(), !on);
  }
}

// Terms as units (term.hpp): the stress terms add their tensors into the one stress S of (8),
// so the accelerations with both on are the sum of each one's: (8) is linear in S, and the only
// difference is the rounding of tau + phi (relative 1e-12 of the largest acceleration is 10^4
// ulps, far below any physical change and far above the rounding of ~50 pair sums).
const std::string kImpact =
    kImpactBase + "x_min = -0.006\nwalls = [\"bottom\", \"left\", \"right\"]\n";

TEST(Rhs, StressTermsAddUp) {
  const std::vector<std::string> base{"physics.artificial_viscosity=false", "physics.xsph=false",
                                      "physics.pressure=false"};
  auto accel = [&](bool viscous, bool surface) {
    auto sets = base;
    sets.push_back(std::string("physics.viscosity=") + (viscous ? "true" : "false"));
    sets.push_back(std::string("physics.surface_tension=") + (surface ? "true" : "false"));
    const Scene s = load_scene_text(kImpact, "impact.toml", sets);
    const Layout L = make_layout(s);
    RightHandSide f(s, L);
    const auto y = disordered_state(L, 3);
    std::vector<double> yd(y.size());
    f.evaluate(0, y.data(), yd.data());
    const std::size_t n = L.fluid.size();
    return std::vector<double>(yd.begin() + 2 * static_cast<std::ptrdiff_t>(n),
                               yd.begin() + 4 * static_cast<std::ptrdiff_t>(n));
  };
  const auto none = accel(false, false), v = accel(true, false), sf = accel(false, true),
             both = accel(true, true);
  double worst = 0, scale = 0;
  for (std::size_t k = 0; k < both.size(); ++k) {
    worst = std::max(worst, std::abs(both[k] - (v[k] + sf[k] - none[k])));
    scale = std::max({scale, std::abs(v[k] - none[k]), std::abs(sf[k] - none[k])});
  }
  ASSERT_GT(scale, 0);  // both terms act
  EXPECT_LT(worst / scale, 1e-12);
}

// Whether the pair loop may filter its candidates on the fly follows from what the enabled terms
// declare: any term that reads the fluid's lists makes the right-hand side store them.
TEST(Rhs, FusionFollowsTheTermsNeeds) {
  const std::vector<std::string> bare{"physics.viscosity=false", "physics.surface_tension=false"};
  const std::vector<std::pair<std::string, bool>> cases{
      {"physics.xsph=true", true},  // Pi and XSPH act inside the pair loop: fused
      {"physics.viscosity=true", false},
      {"physics.surface_tension=true", false},
      {"physics.density_diffusion=molteni", false}};
  for (const auto& [set, fused] : cases) {
    auto sets = bare;
    sets.push_back(set);
    const Scene s = load_scene_text(kImpact, "impact.toml", sets);
    const Layout L = make_layout(s);
    const RightHandSide f(s, L);
    EXPECT_EQ(f.pairs_on_the_fly(), fused) << set;
  }
}

// Wall repulsion (src/terms/wall_repulsion.cpp): a particle moved to r = 0.3 d0 above the bottom
// wall line gets exactly c^2 [(r0/r)^12 - (r0/r)^4] / r upwards, r0 = d0/2, on top of everything
// else; every other particle, at d0 or more from every wall, gets nothing.
TEST(Rhs, WallRepulsionPushesOnlyWithinHalfASpacing) {
  auto rates = [](bool on, std::size_t* moved, double* r, double* c, double* d0) {
    const Scene s = load_scene_text(
        kImpact, "impact.toml", {std::string("physics.wall_repulsion=") + (on ? "true" : "false")});
    const Layout L = make_layout(s);
    RightHandSide f(s, L);
    const std::size_t n = L.fluid.size();
    std::vector<double> y(f.state_size()), yd(y.size());
    pack_initial_state(L.fluid, y.data());
    *moved = static_cast<std::size_t>(
        std::min_element(y.begin() + static_cast<std::ptrdiff_t>(n),
                         y.begin() + 2 * static_cast<std::ptrdiff_t>(n)) -
        (y.begin() + static_cast<std::ptrdiff_t>(n)));  // a particle of the bottom row
    y[n + *moved] = L.lines.bottom + 0.3 * L.d0;
    f.evaluate(0, y.data(), yd.data());
    *r = 0.3 * L.d0, *c = s.fluid.c, *d0 = L.d0;
    return yd;
  };
  std::size_t i = 0;
  double r = 0, c = 0, d0 = 0;
  const auto off = rates(false, &i, &r, &c, &d0), on = rates(true, &i, &r, &c, &d0);
  const std::size_t n = off.size() / 5;
  const double q = 0.5 * d0 / r;
  const double expected = c * c * (std::pow(q, 12) - std::pow(q, 4)) / r;
  EXPECT_NEAR(on[3 * n + i] - off[3 * n + i], expected, 1e-9 * expected);
  for (std::size_t k = 0; k < 5 * n; ++k) {
    if (k == 3 * n + i) continue;
    EXPECT_EQ(on[k], off[k]) << k;
  }
}

TEST(Rhs, ResultDoesNotDependOnThreadCount) {
  const Scene s = load_scene_text(kFreeDrop, "drop.toml");
  const Layout L = make_layout(s);
  const auto y = disordered_state(L, 2);
  std::vector<std::vector<double>> out;
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    RightHandSide f(s, L);
    out.emplace_back(f.state_size());
    f.evaluate(0, y.data(), out.back().data());
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(out[0], out[1]);  // bitwise: every particle gathers its own sums in a fixed order
  EXPECT_EQ(out[0], out[2]);
}

TEST(Rhs, SymmetryPlaneMatchesTheFullDomain) {
  const Scene half = load_scene_text(
      kImpactBase + "symmetry_plane = true\nx_min = 0.0\nwalls = [\"bottom\", \"right\"]\n",
      "half.toml");
  const Scene full =
      load_scene_text(kImpactBase + "x_min = -0.006\nwalls = [\"tank\"]\n", "full.toml");
  const Layout Lh = make_layout(half), Lf = make_layout(full);
  ASSERT_EQ(2 * Lh.fluid.size(), Lf.fluid.size());
  RightHandSide fh(half, Lh), ff(full, Lf);
  std::vector<double> yh(fh.state_size()), yf(ff.state_size()), dh(fh.state_size()),
      df(ff.state_size());
  pack_initial_state(Lh.fluid, yh.data());
  pack_initial_state(Lf.fluid, yf.data());
  fh.evaluate(0, yh.data(), dh.data());
  ff.evaluate(0, yf.data(), df.data());
  const std::size_t nh = Lh.fluid.size(), nf = Lf.fluid.size();
  std::map<std::pair<long, long>, std::size_t> at;
  for (std::size_t i = 0; i < nf; ++i)
    at[{std::lround(yf[i] * 1e7), std::lround(yf[nf + i] * 1e7)}] = i;
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < nh; ++i) {
    const auto it = at.find({std::lround(yh[i] * 1e7), std::lround(yh[nh + i] * 1e7)});
    ASSERT_NE(it, at.end());
    for (int fld = 0; fld < 5; ++fld) {
      const double a = dh[fld * nh + i], b = df[fld * nf + it->second];
      worst = std::max(worst, std::abs(a - b));
      scale = std::max(scale, std::abs(b));
    }
  }
  // Same sums in another order: equal to rounding relative to the largest derivative.
  EXPECT_LT(worst / scale, 1e-11);
}

TEST(Rhs, WallWithoutTensionPushesAndNeverPulls) {
  // A block on a bottom wall, uniformly under tension (rho = rho0 (1 - 1e-3), so
  // p = -c^2 rho0 1e-3 = -400 Pa everywhere), its first row moved 0.2 d0 towards the wall.
  // With MODEL.md's walls (wall_tension = true) the wall particles take the negative pressure
  // too, and the row, now nearer the wall than the fluid, is pulled further in: the wall is
  // unstable under tension (how case 1's particles crossed it). With wall_tension = false the
  // wall particles are clamped at p = 0 and the row is pulled back by the fluid above it.
  // No gravity, no viscosity: pressure only.
  for (bool tension : {true, false}) {
    Prepared t(kTensionBlock, "tension.toml",
               {tension ? "physics.wall_tension_cover=0" : "physics.wall_tension=false"});
    const Layout& L = t.L;
    const std::size_t n = t.n;
    std::vector<double>& y = t.y;
    for (std::size_t i = 0; i < n; ++i) {
      y[4 * n + i] = 1000.0 * (1.0 - 1e-3);
      if (std::abs(y[n + i] - L.d0) < 0.1 * L.d0) y[n + i] -= 0.2 * L.d0;
    }
    const std::vector<double>& yd = t.evaluate();
    const ParticleArrays& P = t.f.particles();
    double p_min = 0, p_max = -1e9;
    for (std::size_t k = n; k < n + P.nw; ++k) {
      p_min = std::min(p_min, P.p[k]);
      p_max = std::max(p_max, P.p[k]);
    }
    // First fluid row (y = d0), away from the side edges of the block.
    double ay = 0;
    int rows = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (std::abs(y[n + i] - 0.8 * L.d0) < 0.1 * L.d0 && y[i] > 4 * L.h && y[i] < 0.02 - 4 * L.h) {
        ay += yd[3 * n + i];
        ++rows;
      }
    ASSERT_GT(rows, 10);
    ay /= rows;
    // Scale of the accelerations: |p| / (rho0 d0) = 800 m/s^2; measured -162 and +199 m/s^2.
    // In the undisplaced state both are zero to rounding, so 5 % of the scale is a clear sign.
    const double scale = 400.0 / (1000.0 * L.d0);
    if (tension) {
      EXPECT_NEAR(p_min, -400.0, 1e-6);  // Shepard and extrapolation of a uniform -400 Pa
      EXPECT_LT(ay, -0.05 * scale) << "pulled further into the wall";
    } else {
      EXPECT_EQ(p_min, 0.0);  // clamped
      EXPECT_EQ(p_max, 0.0);
      EXPECT_GT(ay, 0.05 * scale) << "pulled back by the fluid above";
    }
  }
}

TEST(Rhs, WallTensionFadesWhereLiquidDoesNotCoverTheWall) {
  // physics.wall_tension_cover (docs/model.md, "Walls under tension"): the block of
  // kTensionBlock made half as wide (x in [0, 0.01] m of a 0.02 m wall), uniformly under tension
  // (p = -400 Pa). Under the block, liquid fills the R-particles' kernels as over a flat wall
  // at rest (coverage 1): they keep MODEL.md's -400 Pa. Past its edge the coverage falls to
  // zero: a particle whose kernel is at most half covered keeps no tension, and the share
  // never rises along the way out.
  std::string text = kTensionBlock;
  text.replace(text.find("size = [0.02, 0.01]"), 19, "size = [0.01, 0.01]");
  Prepared t(text, "cover.toml", {"physics.wall_tension_cover=0.5"});
  const Layout& L = t.L;
  const std::size_t n = t.n;
  for (std::size_t i = 0; i < n; ++i) t.y[4 * n + i] = 1000.0 * (1.0 - 1e-3);
  t.evaluate();
  const ParticleArrays& P = t.f.particles();
  std::map<double, double> p_of_x;  // the R row on the bottom wall line, by x
  for (std::size_t k = 0; k < P.nw; ++k)
    if (L.walls.kind[k] == Kind::WallR && std::abs(L.walls.y[k] - L.lines.bottom) < 1e-12)
      p_of_x[L.walls.x[k]] = P.p[n + k];
  const double edge = 0.01 - 0.5 * L.d0;  // the block's last column, half a spacing inside
  ASSERT_GT(p_of_x.size(), 30u);
  double last = -400.0;
  for (const auto& [x, p] : p_of_x) {
    if (x > L.h && x < edge - 2 * L.h) {
      EXPECT_NEAR(p, -400.0, 1e-6) << x;  // covered: as MODEL.md
    }
    if (x > edge) {
      EXPECT_EQ(p, 0.0) << x;  // at most half covered: no tension
    }
    if (x > 2 * L.h) {
      EXPECT_GE(p, last - 1e-9) << x;  // fades monotonically outwards
    }
    last = p;
  }
  // The coverage the share is measured against is the flat wall's own: an R-particle under
  // the liquid at rest (rho = rho0) sums the same.
  const double x0 = p_of_x.lower_bound(0.005)->first;  // an R-particle in the middle
  double cover = 0;
  const Kernel W(L.h, KernelKind::cubic_spline);
  for (std::size_t i = 0; i < n; ++i)
    cover += L.d0 * L.d0 * W.w(std::hypot(t.y[i] - x0, t.y[n + i] - L.lines.bottom));
  EXPECT_NEAR(cover / flat_wall_cover(L.h, L.d0, KernelKind::cubic_spline), 1.0, 1e-12);
}

TEST(Rhs, ReusedListsGiveTheFreshAnswerBitForBit) {
  // The Verlet lists are reused while no particle has moved skin / 2 = 0.15 h. f must not
  // depend on that history: a right-hand side that reuses its lists and a fresh one give the
  // same bits, with walls (R and I), the symmetry plane's images and every term on.
  const Scene s = load_scene_text(
      kImpactBase + "symmetry_plane = true\nx_min = 0.0\nwalls = [\"bottom\", \"right\"]\n",
      "half.toml");
  const Layout L = make_layout(s);
  const std::size_t n = L.fluid.size();
  RightHandSide reused(s, L);
  std::vector<double> y0(reused.state_size()), yd(reused.state_size()), ref(yd.size());
  pack_initial_state(L.fluid, y0.data());
  reused.evaluate(0, y0.data(), yd.data());
  ASSERT_EQ(reused.rebuilds(), 1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  for (const double move : {0.1, 0.5}) {  // within the skin: lists reused; beyond: rebuilt
    std::vector<double> y = y0;
    for (std::size_t i = 0; i < n; ++i) {  // |displacement| < move h / sqrt(2) ... move h
      y[i] += move / std::sqrt(2.0) * L.h * U(rng);
      y[n + i] += move / std::sqrt(2.0) * L.h * U(rng);
      y[2 * n + i] = 0.5 * U(rng);
      y[3 * n + i] = 0.5 * U(rng);
    }
    const long before = reused.rebuilds();
    reused.evaluate(0, y.data(), yd.data());
    EXPECT_EQ(reused.rebuilds(), before + (move < 0.15 ? 0 : 1)) << "move " << move;
    RightHandSide fresh(s, L);
    fresh.evaluate(0, y.data(), ref.data());
    EXPECT_EQ(yd, ref) << "move " << move;
  }
}

TEST(Rhs, PairsFilteredOnTheFlyGiveTheStoredListsAnswerBitForBit) {
  // Without physical viscosity and surface tension the force pass filters each particle's
  // candidates itself instead of reading stored lists. Same pairs, same order, same kernel
  // values: the same bits, on any number of threads, with walls (R and I), the symmetry
  // plane's images, artificial viscosity, XSPH and gravity on.
  const Scene s = load_scene_text(
      kImpactBase + "symmetry_plane = true\nx_min = 0.0\nwalls = [\"bottom\", \"right\"]\n",
      "half.toml", {"physics.viscosity=false", "physics.surface_tension=false"});
  const Layout L = make_layout(s);
  const auto y = disordered_state(L, 7);
  std::vector<double> stored(5 * L.fluid.size());
  {
    RightHandSide f(s, L);
    f.set_pairs_on_the_fly(false);
    ASSERT_FALSE(f.pairs_on_the_fly());
    f.evaluate(0, y.data(), stored.data());
  }
  const int saved = omp_get_max_threads();
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    RightHandSide f(s, L);
    ASSERT_TRUE(f.pairs_on_the_fly());
    std::vector<double> yd(stored.size());
    f.evaluate(0, y.data(), yd.data());
    EXPECT_EQ(yd, stored) << threads << " threads";
  }
  omp_set_num_threads(saved);
}

TEST(Rhs, WallsNeverMoveAlongTheirNormalAtALidsCorner) {
  // cases/cavity.toml at L/10: its lid slides at U = 1 m/s, the fluid at rest. Every I-particle
  // extrapolates u_I = u_F + (1 + d_I/d_F)(u_wall - u_F) with u_F = 0 here, so it carries
  // (1 + d_I/d_F) times the wall velocity it extrapolates through. Behind the lid that is U.
  // Behind a side wall it is zero, also in the lid's row, where the foot is the lid's corner
  // R-particle (velocity U): a side wall does not move out of the fluid at U. Diagonal
  // I-particles in the corner blocks keep the part of U along their own wall line only.
  Prepared p(
      load_scene(std::string(CROWNSPH_SOURCE_DIR) + "/cases/cavity.toml", {"resolution.d0=0.1"}));
  p.evaluate();
  const ParticleArrays& P = p.f.particles();
  const Layout& L = p.L;
  const WallSet& w = L.walls;
  const double e = 1e-9;
  int lid = 0, side_in_lid_row = 0, corner = 0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    if (w.kind[k] != Kind::WallI) continue;
    const double u = P.u[P.nf + k], v = P.v[P.nf + k], a = 1.0 + w.ratio[k];
    const bool beside = w.x[k] < L.lines.left - e || w.x[k] > L.lines.right + e;
    const bool above = w.y[k] > L.lines.top + e;
    if (above && !beside) {  // behind the lid
      EXPECT_NEAR(u, a, 1e-12);
      EXPECT_NEAR(v, 0.0, 1e-12);
      ++lid;
    } else if (beside && !above) {  // behind a side wall, the lid's row included
      EXPECT_NEAR(u, 0.0, 1e-12) << w.x[k] << ", " << w.y[k];
      EXPECT_NEAR(v, 0.0, 1e-12);
      if (std::abs(w.y[k] - L.lines.top) < e) ++side_in_lid_row;
    } else if (beside && above) {  // a corner block: along the diagonal wall line only
      const double nx = w.probe_x[k] - w.x[k], ny = w.probe_y[k] - w.y[k];
      EXPECT_NEAR(u * nx + v * ny, 0.0, 1e-12);
      ++corner;
    }
  }
  EXPECT_GT(lid, 0);
  EXPECT_EQ(side_in_lid_row, 2 * L.wall_rows);
  EXPECT_GT(corner, 0);
}
