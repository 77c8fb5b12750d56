// The validation scenes of docs/validation.md at coarse resolution (seconds each). Each
// asserts a measured quantity against its reference; the tolerances are argued inline.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>
#include <vector>

#include "crownsph/analysis/measures.hpp"
#include "crownsph/analysis/probes.hpp"
#include "crownsph/layout/layout.hpp"
#include "crownsph/rhs/rhs.hpp"
#include "crownsph/walls/walls.hpp"
#include "run_case.hpp"

using namespace crownsph;
using namespace crownsph::testing;

namespace {
std::size_t count_fluid(const Frame& f) {
  return static_cast<std::size_t>(std::count(f.kind.begin(), f.kind.end(), 0));
}

void expect_no_wall_crossing(const CaseRun& c) {
  // MODEL.md section 3: no fluid particle ever crosses a wall. The frames hold every particle;
  // the check uses the snapped wall lines of the layout.
  const Layout L = make_layout(c.scene);
  for (const auto& f : c.frames) {
    std::size_t past = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.kind[i] == 0)
        past += f.x[i] < L.lines.left || f.x[i] > L.lines.right || f.y[i] < L.lines.bottom ||
                f.y[i] > L.lines.top;
    EXPECT_EQ(past, 0u) << "at t = " << f.time;
  }
}

// The hydrostatic tank at d0 = 0.01 m in its initial state (liquid at rest, p = rho0 g (H - y)
// through the density), with the overrides `sets`.
struct TankAtRest {
  Scene s;
  Layout L;
  std::vector<double> y;
  explicit TankAtRest(const std::vector<std::string>& sets)
      : s(load_scene(case_path("hydrostatic_tank"), with_coarse_d0(sets))),
        L(make_layout(s)),
        y(5 * L.fluid.size()) {
    pack_initial_state(L.fluid, y.data());
  }
  static std::vector<std::string> with_coarse_d0(std::vector<std::string> sets) {
    sets.insert(sets.begin(), "resolution.d0=0.01");
    return sets;
  }
};
}  // namespace

TEST(Validation, HydrostaticTank) {
  const auto c = run_case("hydrostatic_tank",
                          {"resolution.d0=0.01", "output.end_time=1.0", "output.interval=0.05"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  // The wall repulsion is on (the tank has walls) and never pushes a liquid at rest.
  ASSERT_EQ(c.result.term_counters.size(), 1u);
  EXPECT_EQ(c.result.term_counters[0],
            std::make_pair(std::string("wall_repulsion.evaluations_pushing"), 0L));
  const double g = 9.81, H = 0.2, rho0 = 1000;  // block top row at y = H
  auto rms_speed = [](const Frame& f) {
    double s = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.kind[i] == 0) s += f.u[i] * f.u[i] + f.v[i] * f.v[i], ++n;
    return std::sqrt(s / static_cast<double>(n));
  };
  double peak = 0;
  for (const auto& f : c.frames) peak = std::max(peak, rms_speed(f));
  double perr = 0, vmax = 0;
  const std::size_t last = 3;  // average the pressure error over the last frames (0.9 - 1.0 s)
  for (std::size_t k = c.frames.size() - last; k < c.frames.size(); ++k) {
    const Frame& f = c.frames[k];
    const auto fluid = fluid_where(f, [](std::size_t) { return true; });
    double se = 0;
    for (auto i : fluid) {
      const double pe = rho0 * g * (H - f.y[i]);
      se += (f.p[i] - pe) * (f.p[i] - pe);
      vmax = std::max(vmax, std::hypot(f.u[i], f.v[i]));
    }
    perr += std::sqrt(se / static_cast<double>(fluid.size())) / (rho0 * g * H) / last;
  }
  // Kernel truncation at the free surface and at the walls gives local errors O(d0/H) = 5% here;
  // the RMS over the depth, measured 2-4% at d0 = 0.01 and 0.6% at 0.005 (docs/validation.md).
  EXPECT_LT(perr, 0.05);
  // Settling: the start-up disturbance (from the bottom corners) decays. Residual speeds are
  // acoustic noise, a few % of sqrt(g H) = 1.4 m/s.
  EXPECT_LT(rms_speed(c.frames.back()), 0.5 * peak);
  EXPECT_LT(vmax, 0.05 * std::sqrt(g * H));
  EXPECT_EQ(count_fluid(c.frames.back()), count_fluid(c.frames.front()));  // mass: no particle lost
  expect_no_wall_crossing(c);
}

// Walls that never leak (issue 17; docs/model.md): the coarse dam break to T = 3 with MLS on,
// off and with delta-SPH. At a/40 with MLS off and no wall repulsion a particle passed the left
// wall at 0.525 s and the run stopped (measured); with it every frame keeps the fluid at least
// 0.50 d0 from every wall line (measured 0.500, 0.514, 0.532). The bound 0.4 d0 leaves room for a
// faster approach: the push grows as r^-13 below 0.5 d0.
class DamBreakWalls : public ::testing::TestWithParam<const char*> {};

TEST_P(DamBreakWalls, NoFluidPastAnyWallInAnyFrame) {
  std::vector<std::string> sets{"resolution.d0=0.025"};
  const std::string v = GetParam();
  if (v != "mls") sets.emplace_back("physics.mls=false");
  if (v == "fourtakas") sets.emplace_back("physics.density_diffusion=fourtakas");
  const auto c = run_case("dam_break", sets);
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  EXPECT_NEAR(c.frames.back().time, 0.675, 1e-9);  // T = t sqrt(2g/a) = 2.99
  expect_no_wall_crossing(c);
  const Layout L = make_layout(c.scene);
  for (const auto& f : c.frames) {
    std::vector<double> x, y;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.kind[i] == 0) x.push_back(f.x[i]), y.push_back(f.y[i]);
    EXPECT_GT(wall_clearance(L.lines, x.data(), y.data(), x.size()), 0.4 * L.d0)
        << "t = " << f.time;
  }
  EXPECT_EQ(count_fluid(c.frames.back()), count_fluid(c.frames.front()));
}

INSTANTIATE_TEST_SUITE_P(Validation, DamBreakWalls, ::testing::Values("mls", "no_mls", "fourtakas"),
                         [](const auto& info) { return std::string(info.param); });

TEST(Validation, DamBreakSurgeFront) {
  // Martin & Moyce (1952), a = 1 m, coarse d0 = a/20.
  const auto c = run_case("dam_break", {"resolution.d0=0.05"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  const double a = 1.0, g = 9.81;
  std::vector<double> T, Z;
  for (const auto& f : c.frames) {
    double front = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.kind[i] == 0) front = std::max(front, f.x[i]);
    T.push_back(f.time * std::sqrt(2 * g / a));
    Z.push_back(front / a);
  }
  const double exp_pts[][2] = {{0.41, 1.11}, {0.84, 1.22}, {1.19, 1.44}, {1.43, 1.67}, {1.63, 1.89},
                               {1.83, 2.11}, {1.98, 2.33}, {2.20, 2.56}, {2.32, 2.78}, {2.51, 3.00},
                               {2.65, 3.22}, {2.83, 3.44}, {2.98, 3.67}};  // before the far wall
  for (const auto& e : exp_pts) {
    const auto k = static_cast<std::size_t>(std::upper_bound(T.begin(), T.end(), e[0]) - T.begin());
    ASSERT_GT(k, 0u);
    ASSERT_LT(k, T.size());
    const double z = Z[k - 1] + (Z[k] - Z[k - 1]) * (e[0] - T[k - 1]) / (T[k] - T[k - 1]);
    // SPH fronts run 5-15% ahead of these points (the experiment's gate release delays it;
    // the same lead is in Colagrossi & Landrini 2003). 20% bound on the relative error...
    EXPECT_LT(std::abs(z - e[1]) / e[1], 0.20) << "T = " << e[0];
    // ...and never faster than the shallow-water (Ritter) front Z = 1 + 2T, a hard upper bound.
    EXPECT_LT(z, 1 + 2 * e[0]) << "T = " << e[0];
  }
  EXPECT_EQ(count_fluid(c.frames.back()), count_fluid(c.frames.front()));
  expect_no_wall_crossing(c);
}

namespace {
struct Ellipse {
  double A, a;
};
// dA/dt = A^2 (a^4 - 1)/(a^4 + 1), da/dt = -a A by RK4 at 1e-7 s (error << 1e-8).
Ellipse ellipse_at(double t_end) {
  Ellipse s{100.0, 1.0};
  auto F = [](Ellipse e) {
    return Ellipse{e.A * e.A * (std::pow(e.a, 4) - 1) / (std::pow(e.a, 4) + 1), -e.a * e.A};
  };
  const int n = static_cast<int>(std::ceil(t_end / 1e-7));
  const double dt = t_end / n;
  for (int k = 0; k < n; ++k) {
    const Ellipse k1 = F(s), k2 = F({s.A + 0.5 * dt * k1.A, s.a + 0.5 * dt * k1.a});
    const Ellipse k3 = F({s.A + 0.5 * dt * k2.A, s.a + 0.5 * dt * k2.a}),
                  k4 = F({s.A + dt * k3.A, s.a + dt * k3.a});
    s.A += dt / 6 * (k1.A + 2 * k2.A + 2 * k3.A + k4.A);
    s.a += dt / 6 * (k1.a + 2 * k2.a + 2 * k3.a + k4.a);
  }
  return s;
}
double second_moment_y(const Frame& f) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < f.size(); ++i) s += f.y[i] * f.y[i], ++n;
  return s / static_cast<double>(n);
}
}  // namespace

TEST(Validation, EllipticalDrop) {
  const auto c = run_case("elliptical_drop", {"resolution.d0=0.05", "output.interval=0.0001"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  EXPECT_NEAR(1.0 / ellipse_at(0.0076).a, 1.9445, 1e-4);  // the reference value
  // Semi-axis b from the second moment, <y^2> = b^2/4 for a uniform ellipse, taken relative to
  // t = 0 so that the lattice's own discretisation of the circle cancels.
  const double m0 = second_moment_y(c.frames.front());
  double mean_p = 0, mean_p_exact = 0;
  for (const auto& f : c.frames) {
    const Ellipse e = ellipse_at(f.time);
    const double b = std::sqrt(second_moment_y(f) / m0), b_exact = 1.0 / e.a;
    // Measured 0.03% at d0 = 0.025, 0.1% here; 1% bound leaves room for the coarse lattice.
    EXPECT_NEAR(b / b_exact, 1.0, 0.01) << "t = " << f.time;
    const double dA = e.A * e.A * (std::pow(e.a, 4) - 1) / (std::pow(e.a, 4) + 1);
    mean_p_exact += 0.5 * 1000.0 * e.a * e.a * (e.A * e.A - dA);
    const auto centre =
        fluid_where(f, [&](std::size_t i) { return std::hypot(f.x[i] / e.a, f.y[i] * e.a) < 0.2; });
    double p = 0;
    for (auto i : centre) p += f.p[i];
    mean_p += p / static_cast<double>(centre.size());
  }
  // The weakly compressible pressure rings acoustically (+-40%, period ~ R/c) about the
  // incompressible value with no artificial viscosity to damp it; its time mean over 77 frames
  // follows the analytic mean p0 = (rho/2) a^2 (A^2 - dA/dt) to within 15%.
  EXPECT_NEAR(mean_p / mean_p_exact, 1.0, 0.15);
}

// The least-squares slope of y against x.
static double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n;
  const double my = std::accumulate(y.begin(), y.end(), 0.0) / n;
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < x.size(); ++k)
    sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx);
  return sxy / sxx;
}

// The drop's inside pressure (measure_drop: the mean over r < R/2 about the centroid, R the
// radius of a disc of the liquid's area, as diagnostics.csv's drop_pressure_inside), averaged
// over the frames from `from` [s] on, and how many frames that is.
static std::pair<double, int> inside_pressure(const CaseRun& c, double from) {
  double p_sum = 0;
  int frames = 0;
  for (const auto& f : c.frames) {
    if (f.time < from) continue;
    const std::size_t n = fluid_where(f, [](std::size_t) { return true; }).size();
    const FluidView v{f.x.data(), f.y.data(), f.u.data(), f.v.data(),
                      f.p.data(), n,          c.scene.d0, c.scene.domain.symmetry_plane};
    p_sum += measure_drop(v).pressure_inside;
    ++frames;
  }
  return {frames ? p_sum / frames : 0.0, frames};
}

TEST(Validation, SquareDropRelaxesToTheLaplacePressure) {
  // A 2 mm square under surface tension (cases/square_drop.toml: csf form, |n| rescaled by the
  // flat band integral, smoothed curvature) at L/20, 60 ms. It must become a circle of the same
  // area, come to rest, and hold p_inside - p_outside = sigma/R (2D Laplace), p_outside = 0.
  const auto c = run_case("square_drop", {"resolution.d0=1e-4"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  const double L = 2e-3, R = L / std::sqrt(std::numbers::pi), laplace = 0.0728 / R;
  struct Centred {  // fluid positions relative to their centroid
    std::vector<double> x, y;
  };
  auto centred = [](const Frame& f) {
    Centred c;
    for (auto i : fluid_where(f, [](std::size_t) { return true; }))
      c.x.push_back(f.x[i]), c.y.push_back(f.y[i]);
    const double n = static_cast<double>(c.x.size());
    const double cx = std::accumulate(c.x.begin(), c.x.end(), 0.0) / n,
                 cy = std::accumulate(c.y.begin(), c.y.end(), 0.0) / n;
    for (auto& v : c.x) v -= cx;
    for (auto& v : c.y) v -= cy;
    return c;
  };
  auto moment = [](const Centred& c) {  // <r^2>
    double m = 0;
    for (std::size_t i = 0; i < c.x.size(); ++i) m += c.x[i] * c.x[i] + c.y[i] * c.y[i];
    return m / static_cast<double>(c.x.size());
  };
  // Same area, round: <r^2> of a uniform disc is R^2/2 = L^2/(2 pi), of the square L^2/6, so
  // the ratio goes to 6/(2 pi) = 0.955. Mass is exact and the density changes by
  // p/(rho c^2) < 0.3 %; the lattice's own discretisation of both shapes cancels in the ratio
  // to O(d0^2/L^2). Measured 0.952 (the compressed surface band); the square is at 1.
  const Centred last = centred(c.frames.back());
  EXPECT_NEAR(moment(last) / moment(centred(c.frames.front())), 6.0 / (2 * std::numbers::pi), 0.01);
  // Round: the outermost particle in each of 36 angular sectors lies within 5 % of R of the
  // others' (measured 2.7 %; the square starts at 34 %).
  std::vector<double> outer(36, 0.0);
  for (std::size_t i = 0; i < last.x.size(); ++i) {
    const double th = std::atan2(last.y[i], last.x[i]) + std::numbers::pi;
    auto& o = outer[std::min<std::size_t>(
        35, static_cast<std::size_t>(th / (2 * std::numbers::pi) * 36))];
    o = std::max(o, std::hypot(last.x[i], last.y[i]));
  }
  const auto [lo, hi] = std::minmax_element(outer.begin(), outer.end());
  EXPECT_LT((*hi - *lo) / R, 0.05);
  // At rest: the rms speed has fallen to under a quarter of its peak while relaxing (measured
  // 1.4 against 32 mm/s; the capillary speed sigma/mu is 1.5 m/s).
  double peak = 0, end = 0;
  for (const auto& f : c.frames) {
    double s = 0;
    for (std::size_t i = 0; i < f.size(); ++i) s += f.u[i] * f.u[i] + f.v[i] * f.v[i];
    end = std::sqrt(s / static_cast<double>(f.size()));
    peak = std::max(peak, end);
  }
  EXPECT_LT(end, 0.25 * peak);
  // Laplace: the mean pressure over r < R/2, averaged over the 16 frames from 30 ms on (the
  // drop still rings acoustically by a few Pa), against sigma/R = 64.5 Pa. Measured +11 % here
  // and +6 % at L/40 (docs/validation.md); single frames range over +5 ... +18 %, and another
  // compiler's last bits take the run along another trajectory, so the bound is 20 %. It still
  // fails the stress form of MODEL.md as written (0.11 sigma/R) and csf without the
  // rescaling (0.23 sigma/R).
  const auto [p_in, frames] = inside_pressure(c, 0.03);
  ASSERT_GT(frames, 10);
  EXPECT_NEAR(p_in / laplace, 1.0, 0.2);
}

TEST(Validation, PairwiseSurfaceTensionHoldsADiscAtTheLaplacePressure) {
  // cases/laplace_disc.toml as shipped (R/d0 = 22.6, d0 = 50 um), 24 ms: a disc at rest must stay
  // round and at rest, with no particle flung out, and hold p_inside = sigma/R. The stress form
  // (7) with the interface delta grows radial spikes here from 1 ms and stops at 11 ms
  // (docs/validation.md section 10). At R/d0 = 11 (d0 = 100 um, 4 times cheaper) the pairwise
  // form with its bulk core holds only 0.82 sigma/R and drifts lower (the same section), so the
  // suite runs the shipped resolution.
  const auto c = run_case("laplace_disc", {"output.end_time=0.024"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  const double R = 2.2568e-3 / 2, laplace = 0.0728 / R, d0 = c.scene.d0;
  const Frame& last = c.frames.back();
  double rmax = 0, rms = 0;
  for (auto i : fluid_where(last, [](std::size_t) { return true; })) {
    rmax = std::max(rmax, std::hypot(last.x[i], last.y[i]));
    rms += last.u[i] * last.u[i] + last.v[i] * last.v[i];
  }
  rms = std::sqrt(rms / static_cast<double>(count_fluid(last)));
  // Round: no particle beyond R + d0 (the lattice disc's outermost centres lie at 0.99 R); a
  // spike or a flung particle would stand out by several d0.
  EXPECT_LT(rmax, R + d0);
  // At rest: under 2 mm/s (measured 1.32 mm/s at 24 ms; the gradient share 0.57, falling from 3.5
  // at 10 ms; sigma/mu = 1.5 m/s, the spikes of the stress form reach 40 mm/s within 1 ms).
  EXPECT_LT(rms, 2e-3);
  // Laplace: the mean pressure over r < R/2, averaged over the frames from 10 ms on, against
  // sigma/R = 64.5 Pa. Single frames ring by +-10 % (an acoustic-capillary mode, 10 ms period),
  // and the window holds one and a half periods: measured -2.4 % here (the gradient share -4.4 %),
  // +2.8 % over 30-60 ms (docs/validation.md). Bound 12 %.
  const auto [p_in, frames] = inside_pressure(c, 0.01);
  ASSERT_GT(frames, 5);
  std::printf("p_in / (sigma/R) = %.4f over %d frames; rms speed %.2e m/s; r_max / R = %.4f\n",
              p_in / laplace, frames, rms, rmax / R);
  EXPECT_NEAR(p_in / laplace, 1.0, 0.12);
}

TEST(Validation, WendlandKernelHoldsTheCoarseDiscAtTheLaplacePressure) {
  // cases/laplace_disc.toml at R/d0 = 11 (d0 = 100 um) with resolution.kernel = "wendland_c2",
  // 60 ms. With the cubic spline this disc holds only 0.775 sigma/R over 30-60 ms (the bulk core
  // bears part of the surface's pull there; docs/validation.md section 10); with Wendland's C2,
  // whose positive Fourier transform rules out pairing, measured 0.896 over the frames from 30 ms
  // (single frames vary with the acoustic-capillary ringing). Bound 12 %, as the disc test
  // above: the spline misses it by 0.1.
  const auto c = run_case("laplace_disc", {"resolution.kernel=wendland_c2", "resolution.d0=1e-4",
                                           "output.end_time=0.06"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  const double R = 2.2568e-3 / 2, laplace = 0.0728 / R, d0 = c.scene.d0;
  const Frame& last = c.frames.back();
  double rmax = 0;
  for (auto i : fluid_where(last, [](std::size_t) { return true; }))
    rmax = std::max(rmax, std::hypot(last.x[i], last.y[i]));
  EXPECT_LT(rmax, R + d0);  // round, nothing flung (the outermost centres at 0.98 R)
  const auto [p_in, frames] = inside_pressure(c, 0.03);
  ASSERT_GT(frames, 5);
  std::printf("p_in / (sigma/R) = %.4f over %d frames; r_max / R = %.4f\n", p_in / laplace, frames,
              rmax / R);
  EXPECT_NEAR(p_in / laplace, 1.0, 0.12);
}

TEST(Validation, PairwiseSquareDropRelaxesToTheLaplacePressure) {
  // cases/laplace_square.toml at L/20 (d0 = 100 um, R/d0 = 11), 40 ms: the square of liquid must
  // round up with no particle flung out and hold sigma/R. The start is violent (the corners are
  // pulled in at up to 0.07 m/s by 2 ms) and leaves the band disordered, where the core pushes
  // pairs apart: the renormalisation counts the core's virial, without which this scene held 0.91
  // sigma/R at L/40.
  const auto c = run_case("laplace_square", {"resolution.d0=1e-4", "output.end_time=0.04"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  const double R = 2e-3 / std::sqrt(std::numbers::pi), laplace = 0.0728 / R, d0 = c.scene.d0;
  const Frame& last = c.frames.back();
  double rmax = 0;
  for (auto i : fluid_where(last, [](std::size_t) { return true; }))
    rmax = std::max(rmax, std::hypot(last.x[i], last.y[i]));
  // Round: the square's corners stood out at 1.25 R; measured 1.008 R at 40 ms (the gradient
  // share: 1.07 R, a corner particle that stays a little proud); a flung particle would stand out
  // by many d0.
  EXPECT_LT(rmax, R + d0);
  // Laplace: the mean pressure over r < R/2 from 20 ms (round and rung down) to 40 ms: measured
  // -9.3 % here (the gradient share +5.1 %); -1.1 % and -1.65 % at L/40 and L/80, the means over
  // Courant numbers 0.27-0.33 over 30-60 ms (docs/validation.md section 10). Bound 15 % at this
  // coarse resolution, where R/d0 = 11 (the disc of that size reads -22 % with this share).
  const auto [p_in, frames] = inside_pressure(c, 0.02);
  ASSERT_GT(frames, 5);
  std::printf("p_in / (sigma/R) = %.4f over %d frames; r_max / R = %.4f\n", p_in / laplace, frames,
              rmax / R);
  EXPECT_NEAR(p_in / laplace, 1.0, 0.15);
}

// The tension of a free sheet 4 rows thick (cases/taylor_culick.toml, 2 mm of half-length) with
// the pairwise form, in units of 2 sigma: the only force on the half-sheet is the pull of the other
// half across the symmetry plane, the sheet's tension, 2 sigma if each face carries sigma. Its
// x-momentum, fitted over 0.4 ms (the pressure in the bands answers within 10 us).
TEST(Validation, PairwiseSheetPullsWithTwiceSigma) {
  const auto c =
      run_case("taylor_culick",
               {"output.end_time=4e-4", "output.interval=5e-5",
                "block=[{corner=[0.0, -1.0e-4], size=[2.0e-3, 2.0e-4], hydrostatic=false}]"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  const double m = c.scene.fluid.rho0 * c.scene.d0 * c.scene.d0;
  std::vector<double> t, px;
  for (const auto& f : c.frames) {
    double p = 0;
    for (auto i : fluid_where(f, [](std::size_t) { return true; })) p += m * f.u[i];
    t.push_back(f.time);
    px.push_back(p);
  }
  const double tension = -least_squares_slope(t, px) / (2 * 0.0728);
  std::printf("tension / (2 sigma) = %.4f\n", tension);
  // k is calibrated with the band's pressures on a deep lattice face, and a 4-row sheet's faces
  // overlap by a row: measured 0.9998. Bound 3 %: calibrated on the pairs' Kirkwood-Buff
  // tension alone (retired) the sheet carried 0.933, which misses it.
  EXPECT_NEAR(tension, 1.0, 0.03);
}

TEST(Validation, DropImpactCoarse) {
  const auto c = run_case("paper_case2_coarse", {"output.end_time=1e-3", "output.interval=2.5e-4"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  const Frame& f = c.frames.back();
  const double d0 = c.scene.d0, film_top = c.scene.film.thickness, D = c.scene.drop.diameter;
  // A crown: liquid outside the drop's footprint (|x| > D/2) rising several d0 above the film.
  double crown = 0;
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f.kind[i] == 0 && std::abs(f.x[i]) > 0.5 * D) crown = std::max(crown, f.y[i] - film_top);
  EXPECT_GT(crown, 5 * d0);
  EXPECT_EQ(count_fluid(f), count_fluid(c.frames.front()));
  expect_no_wall_crossing(c);
}

TEST(Validation, DropImpactRunsWithEveryIntegrator) {
  for (const std::string method : {"pc", "arkode-erk", "cvode-adams"}) {
    for (const std::string mode : {"hook", "reset"}) {
      if (mode == "reset" && method != "arkode-erk") continue;
      std::vector<std::string> sets = {"integrator.method=" + method, "integrator.step_log=true",
                                       "output.end_time=2e-4", "output.interval=1e-4"};
      if (method == "arkode-erk") sets.push_back("integrator.mls_mode=" + mode);
      const auto c = run_case("paper_case2_coarse", sets);
      EXPECT_EQ(c.result.status, "finished") << method << ": " << c.result.message;
      EXPECT_GT(c.result.stats.steps, 0) << method;
      // MLS re-initialisation on exactly every K-th accepted step (K = 20).
      EXPECT_EQ(c.result.mls_applications, c.result.stats.steps / 20) << method << " " << mode;
      EXPECT_EQ(c.step_log_rows, c.result.stats.steps)
          << method << " " << mode;  // one row per step
      // The per-step columns add up to the run's totals.
      EXPECT_EQ(c.step_log_rejected, c.result.stats.error_test_failures) << method << " " << mode;
      EXPECT_EQ(c.step_log_limited, c.result.stats.stability_limited_steps)
          << method << " " << mode;
      expect_no_wall_crossing(c);
    }
  }
}

namespace {

// Morris, Fox & Zhu 1997, eq. (21): the start-up of Poiseuille flow between walls at y = 0
// and y = L driven by a body force F from rest, v(y, t) = F y (L - y) / (2 nu) minus a sine
// series that decays with exp(-(2n+1)^2 pi^2 nu t / L^2). 200 terms: the series' tail is below
// 1e-9 v0 for t >= 0.05 s.
double poiseuille(double y, double t, double F, double nu, double L) {
  double v = F / (2 * nu) * y * (L - y);
  for (int n = 0; n < 200; ++n) {
    const double k = 2 * n + 1, pi = std::numbers::pi;
    v -= 4 * F * L * L / (nu * pi * pi * pi * k * k * k) * std::sin(pi * y * k / L) *
         std::exp(-k * k * pi * pi * nu * t / (L * L));
  }
  return v;
}

// Couette start-up, top wall at y = L sliding at U0 from t = 0, bottom at rest: U0 y / L plus
// sum_n 2 U0 (-1)^n / (n pi) sin(n pi y / L) exp(-n^2 pi^2 nu t / L^2) (the Fourier series of
// -U0 y / L at t = 0); 400 terms.
double couette(double y, double t, double U0, double nu, double L) {
  double v = U0 * y / L;
  for (int n = 1; n <= 400; ++n) {
    const double pi = std::numbers::pi;
    v += 2 * U0 / (n * pi) * (n % 2 ? -1 : 1) * std::sin(n * pi * y / L) *
         std::exp(-n * n * pi * pi * nu * t / (L * L));
  }
  return v;
}

// The largest and the RMS error of u over the fluid against exact(y, t), in units of `scale`,
// over the frames after t = 0.
template <class Exact>
std::pair<double, double> profile_errors(const CaseRun& c, Exact&& exact, double scale) {
  double worst = 0, rms = 0;
  for (std::size_t k = 1; k < c.frames.size(); ++k) {
    const Frame& f = c.frames[k];
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f.kind[i] != 0) continue;
      const double e = (f.u[i] - exact(f.y[i], f.time)) / scale;
      worst = std::max(worst, std::abs(e));
      sum += e * e;
      ++n;
    }
    rms = std::max(rms, std::sqrt(sum / static_cast<double>(n)));
  }
  return {worst, rms};
}

std::pair<double, double> poiseuille_errors(const CaseRun& c) {
  const double F = 2e-4, nu = 1e-6, L = 1e-3;
  return profile_errors(
      c, [&](double y, double t) { return poiseuille(y, t, F, nu, L); }, F * L * L / (8 * nu));
}

}  // namespace

// Issue 16: the viscous term against an exact viscous flow. At L/d0 = 20 (the shipped scene)
// Morris' form is within 0.43 % of v0 everywhere at every output time (measured; 0.30 % at 40,
// docs/validation.md): asserted at 1 %, the goal at 40. The paper's stress form (9) leaves an
// odd-even velocity mode between rows that its two first derivatives do not see (3.3 % RMS,
// 4.6 % max at 20, no better at 40): the test tells the two apart.
TEST(Validation, PoiseuilleFlowMatchesTheSeries) {
  const auto morris = run_case("poiseuille", {});
  ASSERT_EQ(morris.result.status, "finished") << morris.result.message;
  ASSERT_EQ(morris.frames.size(), 6u);
  const auto [worst, rms] = poiseuille_errors(morris);
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(rms, 0.005);
  const auto stress = run_case("poiseuille", {"physics.viscous_form=stress"});
  ASSERT_EQ(stress.result.status, "finished") << stress.result.message;
  EXPECT_GT(poiseuille_errors(stress).second, 0.02);
}

// A wall sliding at a set velocity (R-particles carry it, I-particles extrapolate through it)
// against the Couette start-up. Measured at L/d0 = 20: 0.42 % of U0 at most (0.25 % at 40 at
// t = 0.05 s, 0.10 % later); asserted at 1 %.
TEST(Validation, CouetteStartUpMatchesTheSeries) {
  const auto c = run_case("couette", {});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  ASSERT_EQ(c.frames.size(), 6u);
  const double U0 = 2.5e-5, nu = 1e-6, L = 1e-3;
  const auto [worst, rms] = profile_errors(
      c, [&](double y, double t) { return couette(y, t, U0, nu, L); }, U0);
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(rms, 0.005);
}

// The Taylor-Green vortex, doubly periodic, Re = 100, at 50 x 50 (shifting, Wendland C2): the
// kinetic energy decays as exp(-16 pi^2 nu t / L^2). The rate fitted over [0, 1] s is within
// 0.9 % of it (measured); asserted at 2 %, the goal for the amplitude.
TEST(Validation, TaylorGreenVortexDecaysAtTheViscousRate) {
  const auto c = run_case("taylor_green", {"output.end_time=1.0", "output.interval=0.1"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  const double nu = 0.01, rate = 16 * std::numbers::pi * std::numbers::pi * nu;  // of the energy
  std::vector<double> t, log_ke;
  for (const Frame& f : c.frames) {
    double ke = 0;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (f.kind[i] == 0) ke += f.u[i] * f.u[i] + f.v[i] * f.v[i];
    t.push_back(f.time);
    log_ke.push_back(std::log(ke));
  }
  ASSERT_EQ(t.size(), 11u);
  const double ratio = -least_squares_slope(t, log_ke) / rate;
  std::printf("energy decay rate over [0, 1] s / exact: %.4f\n", ratio);
  EXPECT_NEAR(ratio, 1.0, 0.02);
}

// MLS at fixed times runs with every method: applied at t = 50, 100 and 150 us (not at the
// end), whatever the method's steps.
TEST(Validation, DropImpactWithMlsAtFixedTimes) {
  for (const std::string method : {"pc", "arkode-erk", "cvode-adams"}) {
    const auto c =
        run_case("paper_case2_coarse", {"integrator.method=" + method, "physics.mls_interval=5e-5",
                                        "output.end_time=2e-4", "output.interval=1e-4"});
    EXPECT_EQ(c.result.status, "finished") << method << ": " << c.result.message;
    EXPECT_EQ(c.result.mls_applications, 3) << method;
    ASSERT_EQ(c.frames.size(), 3u) << method;
    EXPECT_EQ(c.frames[1].time, 1e-4) << method;
    expect_no_wall_crossing(c);
  }
}

// delta-SPH at the hydrostatic tank's initial state (issue 17), where the density is exactly
// hydrostatic: fourtakas' form, which subtracts the hydrostatic difference of (1), adds nothing
// to drho/dt (to rounding), molteni's adds a spurious rate where the support is cut by a wall
// or the surface, the drift known under gravity. Over 1 s at d0 = H/40 the pressure stays
// within 0.36 % RMS with fourtakas, 1.43 % with molteni, 0.72 % antuono, 0.63 % with MLS
// (docs/validation.md; `compare/validation.py`).
TEST(Validation, DensityDiffusionAtHydrostaticRest) {
  auto drho = [](const std::string& form) {
    TankAtRest t({"physics.density_diffusion=" + form});
    RightHandSide f(t.s, t.L);
    std::vector<double> yd(t.y.size());
    f.evaluate(0, t.y.data(), yd.data());
    const std::size_t n = t.L.fluid.size();
    return std::vector<double>(yd.begin() + 4 * static_cast<long>(n), yd.end());
  };
  const auto none = drho("none"), fourtakas = drho("fourtakas"), molteni = drho("molteni");
  double df = 0, dm = 0, scale = 0;
  for (std::size_t i = 0; i < none.size(); ++i) {
    df = std::max(df, std::abs(fourtakas[i] - none[i]));
    dm = std::max(dm, std::abs(molteni[i] - none[i]));
    scale = std::max(scale, std::abs(molteni[i] - none[i]));
  }
  std::printf("largest added drho/dt: fourtakas %.3e, molteni %.3e kg/m^3/s\n", df, dm);
  ASSERT_GT(scale, 0.0);
  EXPECT_LT(df, 1e-9 * dm);  // rounding of the hydrostatic difference only
  EXPECT_GT(dm, 1e-3);       // molteni's drift source at the walls [kg/m^3/s]
}

// Every delta-SPH form runs the coarse impact with every method (issue 17's done-when).
TEST(Validation, DropImpactWithDensityDiffusion) {
  for (const std::string form : {"molteni", "antuono", "fourtakas"})
    for (const std::string method : {"pc", "arkode-erk", "cvode-adams"}) {
      const auto c = run_case("paper_case2_coarse",
                              {"integrator.method=" + method, "physics.density_diffusion=" + form,
                               "output.end_time=5e-5", "output.interval=5e-5"});
      EXPECT_EQ(c.result.status, "finished") << form << ", " << method << ": " << c.result.message;
    }
}

// Issue 17: a hook that only reads the state costs no evaluation. With MLS off (or at fixed
// times) ERK takes as many evaluations per step as its table has new stages, the FSAL stage
// reused: Bogacki-Shampine 3, Dormand-Prince 6. With the post-processing function set, as for
// MLS every K steps, ARKODE 6.4.1 evaluated f afresh after every step: 4 and 7 (measured: 401
// and 702 evaluations for 100 steps, now 301 and 602).
TEST(Validation, ReadOnlyHooksCostNoEvaluation) {
  for (const auto& [table, stages] : {std::pair<std::string, long>{"BOGACKI_SHAMPINE_4_2_3", 3},
                                      {"DORMAND_PRINCE_7_4_5", 6},
                                      {"RDPK3SpFSAL35", 5},
                                      {"RDPK3Sp35", 5}}) {
    const auto c =
        run_case("paper_case2_coarse",
                 {"integrator.method=arkode-erk", "integrator.table=" + table, "integrator.dt=5e-7",
                  "physics.mls=false", "output.end_time=5e-5", "output.interval=5e-5"});
    ASSERT_EQ(c.result.status, "finished") << c.result.message;
    const auto& st = c.result.stats;
    EXPECT_EQ(st.steps, 100) << table;
    EXPECT_LE(st.rhs_evals, stages * st.steps + 2) << table;  // + the first FSAL stage
  }
}

// The generalised wall (physics.wall_model = "adami", issue 46) continues the fluid's hydrostatic
// pressure into the wall rows: at the tank's initial state (liquid at rest, p = rho0 g (H - y)
// through the density) every wall particle under the liquid should read rho0 g (H - y_w). The
// paper's walls give the R-row the Shepard mean of the fluid above it, about rho0 g 1.2 d0 short,
// and copy that gradient into the I-rows.
TEST(Validation, GeneralisedWallsContinueTheHydrostaticPressure) {
  auto wall_error = [](const std::string& model) {
    TankAtRest t({"physics.wall_model=" + model});
    const Layout& L = t.L;
    RightHandSide f(t.s, L);
    f.prepare(t.y.data());
    const ParticleArrays& P = f.particles();
    const double g = 9.81, H = 0.2, rho0 = 1000, h = L.h;
    double se = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < P.nw; ++k) {
      const std::size_t i = P.nf + k;
      if (P.y[i] > H - 2 * h) continue;  // near or above the free surface: not full
      // Rows deeper than 2h from the liquid are no fluid particle's neighbours (dry, p = 0).
      const double gx =
          std::max({L.lines.left + L.d0 - P.x[i], P.x[i] - L.lines.right + L.d0, 0.0});
      const double gy = std::max(L.lines.bottom + L.d0 - P.y[i], 0.0);
      if (std::hypot(gx, gy) >= 2 * h) continue;
      const double pe = rho0 * g * (H - P.y[i]);
      se += (P.p[i] - pe) * (P.p[i] - pe);
      ++n;
    }
    return std::sqrt(se / static_cast<double>(n)) / (rho0 * g * H);
  };
  const double adami = wall_error("adami"), paper = wall_error("paper");
  std::printf("RMS wall pressure error / (rho0 g H): adami %.4f, paper %.4f\n", adami, paper);
  // Exact for a linear pressure but for the density's own hydrostatic variation in rho_f g . r_wf
  // (g H / c^2 = 0.5 %, times the few d0 between wall and fluid): measured 0.0003 against the
  // paper walls' 0.053 at d0 = 0.01.
  EXPECT_LT(adami, 0.003);
  EXPECT_GT(paper, 10 * adami);
}

// Pressure probes (analysis/probes.hpp) on the tank at hydrostatic rest: a floor sensor, a
// sensor along the side wall and a dry one above the liquid read rho0 g (H - y) and 0.
TEST(Validation, ProbesReadTheHydrostaticWallPressure) {
  const TankAtRest t({});
  const Scene& s = t.s;
  const Layout& L = t.L;
  const std::vector<double>& y = t.y;
  const double g = 9.81, H = 0.2, rho0 = 1000, xc = 0.5 * (L.lines.left + L.lines.right);
  const std::vector<ProbeSpec> specs{{"floor", {xc, L.lines.bottom}, {xc, L.lines.bottom}, 0},
                                     {"side", {L.lines.left, 0.05}, {L.lines.left, 0.1}, 0},
                                     {"dry", {xc, 0.28}, {xc, 0.28}, 0}};
  const Probes probes(specs, L.d0, Kernel(L.h, s.kernel));
  const std::size_t n = L.fluid.size();
  const ModelParams mp = model_params(s, L);
  const std::vector<double> p =
      probes.readings(probes.sums({y.data(), y.data() + n, y.data() + 4 * n, n, mp, L.ghosts}));
  const double pg = rho0 * g * H;
  std::printf("probes / (rho0 g H): floor %.5f (exact %.5f), side %.5f (exact %.5f), dry %g\n",
              p[0] / pg, (H - L.lines.bottom) / H, p[1] / pg, (H - 0.075) / H, p[2]);
  // The extrapolation is exact for a linear pressure but for the density's own variation in
  // rho_f g . r_sf: at most (g H / c^2) (2h / H) = 0.5 % x 0.15 = 7.5e-4 rho0 g H (measured:
  // 2.5e-4 on the floor). The side sensor, the mean over its length, is horizontal: exact.
  EXPECT_NEAR(p[0], rho0 * g * (H - L.lines.bottom), 1e-3 * pg);
  EXPECT_NEAR(p[1], rho0 * g * (H - 0.075), 1e-4 * pg);
  EXPECT_EQ(p[2], 0.0);  // no fluid within 2h: the ambient gauge pressure
}

// The dam break of Buchner 2002 (cases/dam_break_buchner.toml) at H/20: the run goes through
// the far-wall impact and the plunging jet to t sqrt(g/H) = 7, no particle leaves the tank, and
// sensor P1's pressure, averaged over t sqrt(g/H) in [3, 7] (after the impact's transient),
// matches the experiment's average over the same time.
TEST(Validation, DamBreakWallPressureMatchesBuchner) {
  const CaseRun c = run_case("dam_break_buchner", {"resolution.d0=0.03", "output.interval=0.25"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  const double ts = std::sqrt(9.81 / 0.6), pg = 1000 * 9.81 * 0.6;
  for (const Frame& f : c.frames) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f.kind[i] != 0) continue;
      ASSERT_TRUE(f.x[i] > 0 && f.x[i] < 3.2196 && f.y[i] > 0) << f.time;
    }
  }
  // Time means over [3, 7] by the trapezoid rule: of the run's P1 (column 1) and of Buchner's
  // digitised points (compare/data/buchner2002_pressure_P1.csv, t* and p / (rho g H)).
  auto mean = [](const std::vector<std::vector<double>>& rows, double t_scale, double p_scale) {
    double area = 0, span = 0;
    for (std::size_t k = 1; k < rows.size(); ++k) {
      const double a = std::max(rows[k - 1][0] * t_scale, 3.0),
                   b = std::min(rows[k][0] * t_scale, 7.0);
      if (b <= a) continue;
      area += 0.5 * (rows[k - 1][1] + rows[k][1]) / p_scale * (b - a);
      span += b - a;
    }
    return area / span;
  };
  const double sim = mean(c.probe_rows, ts, pg);
  const double exp = mean(
      csv_rows(std::string(CROWNSPH_SOURCE_DIR) + "/compare/data/buchner2002_pressure_P1.csv", 5),
      1.0, 1.0);
  std::printf("P1 mean over t* in [3, 7]: %.3f rho g H, Buchner %.3f\n", sim, exp);
  // At H/20 the liquid's depth over the sensor is known to about d0 = H/20, i.e. 0.05 rho g H of
  // hydrostatic pressure; twice that is the bound (measured: 0.605 against 0.55).
  EXPECT_NEAR(sim, exp, 0.1);
}

// Shifting at a free surface (issue 46): the tank's top row keeps only the tangential shift, so
// it is not pushed out of the liquid; a particle displaced inside the liquid is pushed back.
TEST(Validation, ShiftingIsTangentialAtAFreeSurfaceAndRestoresTheLattice) {
  TankAtRest t({"physics.shifting=delta_plus", "physics.xsph=false", "physics.gravity=false"});
  const Scene& s = t.s;
  const Layout& L = t.L;
  RightHandSide f(s, L);
  const std::size_t n = L.fluid.size();
  std::vector<double>& y = t.y;
  std::vector<double> yd(y.size());
  for (std::size_t i = 0; i < n; ++i) y[4 * n + i] = 1000.0;  // uniform: no gravity here
  const double top =
      *std::max_element(y.begin() + static_cast<long>(n), y.begin() + 2 * static_cast<long>(n));
  // One interior particle, far from walls and surface, displaced by 0.2 d0 along x.
  const double d0 = L.d0, xc = 0.5 * (L.lines.left + L.lines.right);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::hypot(y[i] - xc, y[n + i] - 0.1) < std::hypot(y[moved] - xc, y[n + moved] - 0.1))
      moved = i;
  y[moved] += 0.2 * d0;
  f.evaluate(0, y.data(), yd.data());
  const double U = 0.1 * s.fluid.c;  // the default shifting speed
  double top_normal = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (y[n + i] > top - 0.5 * d0 && std::abs(y[i] - xc) < 0.2 * (L.lines.right - L.lines.left))
      top_normal = std::max(top_normal, std::abs(yd[n + i]));
  std::printf("top row |dy/dt| %.3e m/s; displaced particle dx/dt %.3e m/s (U = %g)\n", top_normal,
              yd[moved], U);
  // By symmetry the normal is vertical there and the projection removes the whole vertical part:
  // round-off only. Without the projection the top row moves out at a fair share of U.
  EXPECT_LT(top_normal, 1e-12 * U);
  EXPECT_LT(yd[moved], -1e-3 * U);  // back towards its lattice site
}

// Lid-driven cavity (issue 46) at L/25 to 10 s: with shifting the scene runs to steady state, and
// the centreline's u lies near Ghia, Ghia & Shin 1982; without it the lid's corner trips the
// density limit at once.
TEST(Validation, CavityReachesGhiaWithShifting) {
  const auto off = run_case("cavity", {"resolution.d0=0.04", "physics.shifting=none",
                                       "output.end_time=1.0", "output.interval=0.5"});
  EXPECT_EQ(off.result.status, "unstable");
  const auto c = run_case("cavity", {"resolution.d0=0.04", "output.end_time=10.0"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  expect_no_wall_crossing(c);
  // Table I of Ghia et al. at Re = 100, inside the cavity (compare/data/ghia1982_u_centreline.csv).
  const double yg[] = {0.9766, 0.9688, 0.9609, 0.9531, 0.8516, 0.7344, 0.6172, 0.5000,
                       0.4531, 0.2813, 0.1719, 0.1016, 0.0703, 0.0625, 0.0547};
  const double ug[] = {0.84123,  0.78871,  0.73722,  0.68717,  0.23151,
                       0.00332,  -0.13641, -0.20581, -0.21090, -0.15662,
                       -0.10150, -0.06434, -0.04775, -0.04192, -0.03717};
  // u of the fluid within d0 of x = L/2 over the last 5 frames (6-10 s), in bins of d0 along y,
  // each at its particles' mean y (a bin's centre would put the row under the lid, at most
  // 0.96 L, at 0.98 L, where u is 0.1 U higher).
  const double d0 = 0.04;
  const int bins = 25;
  std::vector<double> sum_u(bins, 0.0), sum_y(bins, 0.0), count(bins, 0.0);
  for (std::size_t k = c.frames.size() - 5; k < c.frames.size(); ++k) {
    const Frame& f = c.frames[k];
    for (auto i : fluid_where(f, [&](std::size_t j) { return std::abs(f.x[j] - 0.5) < d0; })) {
      const int b = std::clamp(static_cast<int>(f.y[i] / d0), 0, bins - 1);
      sum_u[b] += f.u[i];
      sum_y[b] += f.y[i];
      count[b] += 1;
    }
  }
  std::vector<double> yb, ub;
  for (int b = 0; b < bins; ++b)
    if (count[b] > 0) yb.push_back(sum_y[b] / count[b]), ub.push_back(sum_u[b] / count[b]);
  double worst = 0;
  for (std::size_t k = 0; k < std::size(yg); ++k) {
    const auto it = std::lower_bound(yb.begin(), yb.end(), yg[k]);
    const std::size_t hi =
        std::clamp<std::size_t>(static_cast<std::size_t>(it - yb.begin()), 1, yb.size() - 1);
    const double t = (yg[k] - yb[hi - 1]) / (yb[hi] - yb[hi - 1]);
    const double u = ub[hi - 1] + std::clamp(t, 0.0, 1.0) * (ub[hi] - ub[hi - 1]);
    worst = std::max(worst, std::abs(u - ug[k]));
  }
  std::printf("largest |u - Ghia| / U on the centreline at L/25: %.4f\n", worst);
  // Measured 0.063 at L/25 over 6-10 s (0.030 at L/50 and 0.024 at L/100 over 15-20 s,
  // docs/validation.md); the bound leaves 0.025 U for the frames' noise (single frames at L/50
  // scatter by 0.01-0.02 U) and fails a scheme that loses the primary vortex, whose centreline
  // speeds are 0.2 U.
  EXPECT_LT(worst, 0.08);
}

// Taylor-Green (issue 46): shifting keeps the particles from clumping at the stagnation points.
// Without shifting the amplitude is 57 % low at 1 s at 50 x 50.
TEST(Validation, TaylorGreenAmplitudeWithAndWithoutShifting) {
  // The largest |amplitude / exp(-8 pi^2 nu t) - 1| over the frames to T [s].
  auto amplitude_error = [](const std::string& shifting, double T) {
    const auto c =
        run_case("taylor_green", {"physics.shifting=" + shifting,
                                  "output.end_time=" + std::to_string(T), "output.interval=0.25"});
    EXPECT_EQ(c.result.status, "finished") << c.result.message;
    auto ke = [](const Frame& f) {
      double e = 0;
      for (std::size_t i = 0; i < f.size(); ++i) e += f.u[i] * f.u[i] + f.v[i] * f.v[i];
      return e;
    };
    double worst = 0;
    for (const Frame& f : c.frames) {
      const double exact = std::exp(-8 * std::numbers::pi * std::numbers::pi * 0.01 * f.time);
      const double e = std::sqrt(ke(f) / ke(c.frames.front())) / exact - 1;
      if (std::abs(e) > std::abs(worst)) worst = e;
    }
    return worst;
  };
  const double on = amplitude_error("delta_plus", 2.0), off = amplitude_error("none", 1.0);
  std::printf("largest amplitude error, 50 x 50: shifting %.4f to 2 s, none %.4f to 1 s\n", on,
              off);
  // Measured -1.8 % at 2 s at 50 x 50 (-0.5 % at 100 x 100, where issue 46 sets 2 %: docs/
  // validation.md). Bound 2.5 %: the 2 % plus room for the rounding of another thread
  // count, which moves a disordered flow's amplitude by about 0.1 %.
  EXPECT_LT(std::abs(on), 0.025);
  EXPECT_LT(off, -0.3);
}
