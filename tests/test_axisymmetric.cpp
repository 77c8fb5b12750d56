// The axisymmetric geometry (domain.geometry = "axisymmetric", issue 48; docs/model.md): x is the
// radius r, y the axis, each particle a ring. Its operators against their cylindrical forms, its
// scenes against 3D analytic laws, and its bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "crownsph/analysis/diagnostics.hpp"
#include "crownsph/error.hpp"
#include "crownsph/layout/layout.hpp"
#include "crownsph/rhs/rhs.hpp"
#include "crownsph/scene/scene.hpp"
#include "run_case.hpp"

using namespace crownsph;
using namespace crownsph::testing;

namespace {

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  return s.replace(s.find(from), from.size(), to);
}

// f's axial acceleration, less the body force, of each column of cases/pipe_poiseuille.toml's
// lattice (by its radius in d0) for an axial velocity v(r) put on it, in units of nu.
std::map<long, double> axial_viscous_rate(const std::vector<std::string>& sets,
                                          double (*v_of_r)(double)) {
  const Scene s = load_scene(case_path("pipe_poiseuille"), sets);
  const Layout L = make_layout(s);
  RightHandSide f(s, L);
  const std::size_t n = L.fluid.size();
  std::vector<double> y(5 * n), yd(5 * n);
  pack_initial_state(L.fluid, y.data());
  for (std::size_t i = 0; i < n; ++i) y[3 * n + i] = v_of_r(y[i]);
  f.evaluate(0, y.data(), yd.data());
  std::map<long, std::pair<double, int>> sum;
  for (std::size_t i = 0; i < n; ++i) {
    auto& c = sum[std::lround(y[i] / L.d0 - 0.5)];
    c.first += yd[3 * n + i] - s.fluid.gravity;
    c.second++;
  }
  std::map<long, double> out;
  for (const auto& [k, c] : sum) out[k] = c.first / c.second / (s.fluid.mu / s.fluid.rho0);
  return out;
}

}  // namespace

TEST(Axisymmetric, ViscousForcesOfAParabolaAreTheCylindersOwn) {
  // v = R^2 - r^2 along the axis: its cylindrical Laplacian is -4 (d2v/dr2 + (1/r) dv/dr), the
  // plane's -2. Morris' form measured -3.977 (the planar -1.989: Wendland C2's lattice error at
  // 1.75 d0, -0.6 %, cases/poiseuille.toml); the stress form, div tau with tau_rz / r, -3.966.
  // Bound 1.5 %: twice the lattice error; a missing or doubled hoop term is off by 50 %. Columns
  // within 2h of the wall (r > 16 d0 for Morris, 13 d0 for the stress form's two sums) see the
  // wall's extrapolated velocities and are not compared.
  const auto parabola = [](double r) { return 1e-6 - r * r; };
  const auto morris = axial_viscous_rate({}, parabola);
  const auto planar =
      axial_viscous_rate({"domain.geometry=planar", "domain.symmetry_plane=true"}, parabola);
  const auto stress = axial_viscous_rate({"physics.viscous_form=stress"}, parabola);
  for (long k = 0; k <= 16; ++k) {
    EXPECT_NEAR(morris.at(k), -4.0, 0.06) << "column " << k;
    EXPECT_NEAR(planar.at(k), -2.0, 0.03) << "column " << k;
    if (k <= 13) {
      EXPECT_NEAR(stress.at(k), -4.0, 0.06) << "column " << k;
    }
  }
  std::printf("column 0: Morris %.4f, planar %.4f, stress %.4f\n", morris.at(0), planar.at(0),
              stress.at(0));
}

TEST(Axisymmetric, PipePoiseuilleReachesTheCylindersProfile) {
  // cases/pipe_poiseuille.toml at R/d0 = 20.5 (R: the wall's R-row, the column beyond x_max) to
  // 1.5 s = 1.5 R^2/nu, the start-up's slowest mode down to 2e-4: u = F (R^2 - r^2) / (4 nu).
  // Measured: the largest error 0.48 % of the centreline speed (0.32 % at R/40.5). Bound 1 %
  // (issue 48). With the wall one column off (x_max as R) the error is 4.4 %.
  const auto c = run_case("pipe_poiseuille", {});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  const Layout L = make_layout(c.scene);
  const double R = L.lines.right, F = c.scene.fluid.gravity;
  const double nu = c.scene.fluid.mu / c.scene.fluid.rho0, v0 = F * R * R / (4 * nu);
  const Frame& f = c.frames.back();
  double worst = 0;
  for (auto i : fluid_where(f, [](std::size_t) { return true; }))
    worst = std::max(worst, std::abs(f.v[i] - F * (R * R - f.x[i] * f.x[i]) / (4 * nu)) / v0);
  std::printf("R/d0 = %.1f: largest error %.4f v0\n", R / L.d0, worst);
  EXPECT_LT(worst, 0.01);
}

TEST(Axisymmetric, CylindricalTankHoldsHydrostaticPressure) {
  // cases/hydrostatic_cylinder.toml at d0 = 10 mm, 1 s: p = rho0 g (H - y). Measured: RMS 1.85 %
  // of rho0 g H (the planar tank 2.5 %), the largest speed 0.027 m/s. Bound 5 %, as the planar
  // tank's test. The mass in diagnostics.csv is the rings', rho0 pi R^2 H exactly on this lattice
  // (sum over columns of 2 pi (i + 1/2) d0^3 = pi R^2 d0 a row), and constant.
  const auto c = run_case("hydrostatic_cylinder", {"resolution.d0=0.01"});
  ASSERT_EQ(c.result.status, "finished") << c.result.message;
  const Frame& f = c.frames.back();
  const double rho0 = c.scene.fluid.rho0, g = 9.81, H = 0.2;
  double sq = 0;
  std::size_t n = 0;
  for (auto i : fluid_where(f, [](std::size_t) { return true; })) {
    const double e = f.p[i] - rho0 * g * (H - f.y[i]);
    sq += e * e, ++n;
  }
  const double rms = std::sqrt(sq / static_cast<double>(n)) / (rho0 * g * H);
  std::printf("RMS of p - rho0 g (H - y): %.4f rho0 g H\n", rms);
  EXPECT_LT(rms, 0.05);
  const Layout L = make_layout(c.scene);
  std::vector<double> y(5 * L.fluid.size());
  pack_initial_state(L.fluid, y.data());
  const DiagnosticsRow d = diagnose(L, y.data(), DiagnosticsSpec{});
  const double columns = 0.2 / L.d0, rows = static_cast<double>(L.fluid.size()) / columns;
  const double cylinder = rho0 * std::numbers::pi * 0.2 * 0.2 * rows * L.d0;  // [kg]
  std::printf("mass %.10g kg, the lattice cylinder's %.10g kg\n", d.mass, cylinder);
  EXPECT_NEAR(d.mass / cylinder, 1.0, 1e-12);
  EXPECT_EQ(d.momentum_x, 0.0);  // rings: no net radial momentum
}

TEST(Axisymmetric, AxialMomentumBalanceOfADisorderedDrop) {
  // A drop on the axis, jittered by 0.2 d0 and 1 % in density, no gravity, walls or tension:
  // |sum_i M_i dv_i/dt| / sum_i M_i |dv_i/dt| with each ring's mass M_i. The plane's pair forces
  // are equal and opposite (6.7e-18 with the symmetry plane), but between rings of different radii
  // they are weighed by the planar masses m_i = M_i / (2 pi r_i), so the axial momentum is
  // conserved to the discretisation, not to rounding: measured 4.4e-4. Bound 1e-3, a regression
  // bound (docs/model.md, "Axisymmetric": the ring form that conserves it exactly broke at the
  // axis).
  const std::string text = R"([fluid]
rho0 = 1000.0
mu = 1.0e-3
c = 5.0
sigma = 0.0
[drop]
diameter = 2.0e-3
center = [0.0, 0.0]
velocity = [0.0, 0.1]
[domain]
geometry = "axisymmetric"
x_min = 0.0
x_max = 4.0e-3
y_min = -4.0e-3
y_max = 4.0e-3
[resolution]
d0 = 1.0e-4
[physics]
gravity = false
[output]
end_time = 1e-3
)";
  for (const char* g : {"axisymmetric", "planar"}) {
    std::vector<std::string> sets{std::string("domain.geometry=") + g};
    if (std::string(g) == "planar") sets.push_back("domain.symmetry_plane=true");
    const Scene s = load_scene_text(text, "drop.toml", sets);
    const Layout L = make_layout(s);
    RightHandSide f(s, L);
    const std::size_t n = L.fluid.size();
    std::vector<double> y(5 * n), yd(5 * n);
    pack_initial_state(L.fluid, y.data());
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jit(-0.2, 0.2);
    for (std::size_t i = 0; i < n; ++i) {
      y[i] += jit(rng) * L.d0, y[n + i] += jit(rng) * L.d0;
      y[4 * n + i] *= 1.0 + 0.01 * jit(rng);
    }
    f.evaluate(0, y.data(), yd.data());
    double pz = 0, scale = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double M = std::string(g) == "planar" ? 1.0 : 2 * std::numbers::pi * L.fluid.x[i];
      pz += M * yd[3 * n + i];
      scale += M * std::abs(yd[3 * n + i]);
    }
    std::printf("%s: |sum M a_z| / sum M |a_z| = %.3e\n", g, std::abs(pz) / scale);
    EXPECT_LT(std::abs(pz) / scale, std::string(g) == "planar" ? 1e-13 : 1e-3);
  }
}

// Bad input (issue 48): each names its file, line and key.
TEST(Axisymmetric, BadInputNamesFileLineAndKey) {
  const std::string base = R"([fluid]
rho0 = 1000.0
mu = 1.0e-3
c = 5.0
[[block]]
corner = [0.0, 0.0]
size = [1.0e-3, 1.0e-3]
[domain]
geometry = "axisymmetric"
x_min = 0.0
x_max = 2.0e-3
y_max = 2.0e-3
walls = ["bottom", "right"]
[resolution]
d0 = 1.0e-4
[physics]
surface_tension = false
[output]
end_time = 1e-3
)";
  auto error_of = [&](const std::vector<std::string>& sets, const std::string& text = "") {
    try {
      load_scene_text(text.empty() ? base : text, "a.toml", sets);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_TRUE(error_of({}) == "no error") << error_of({});
  EXPECT_EQ(
      error_of({"domain.geometry=\"conical\""})
          .rfind("--set[1]:1: domain.geometry: 'conical' is not one of: planar, axisymmetric", 0),
      0u)
      << error_of({"domain.geometry=\"conical\""});
  EXPECT_NE(error_of({"domain.walls=[\"bottom\", \"left\"]"})
                .find("domain.walls: the axis r = 0 is not a wall"),
            std::string::npos);
  EXPECT_NE(
      error_of({"domain.walls=[\"tank\"]"}).find("domain.walls: the axis r = 0 is not a wall"),
      std::string::npos);
  EXPECT_NE(error_of({"domain.walls=[\"bottom\"]", "domain.periodic=[\"x\"]"})
                .find("domain.periodic: an axisymmetric scene's x is the radius"),
            std::string::npos);
  EXPECT_NE(
      error_of({"domain.x_min=-1.0e-3"}).find("domain.x_min: must be 0 in an axisymmetric scene"),
      std::string::npos);
  EXPECT_NE(error_of({"domain.symmetry_plane=false"})
                .find("domain.symmetry_plane: an axisymmetric scene mirrors its axis"),
            std::string::npos);
  EXPECT_NE(error_of({"block=[{corner=[-1.0e-3, 0.0], size=[1.0e-3, 1.0e-3]}]"})
                .find("block: an axisymmetric scene has no particles at r < 0"),
            std::string::npos);
  EXPECT_NE(error_of({"physics.surface_tension=true", "fluid.sigma=0.07"})
                .find("fluid.sigma: surface tension is not yet available in an axisymmetric scene"),
            std::string::npos);
  EXPECT_NE(error_of({"physics.shifting=\"delta_plus\"", "physics.xsph=false"})
                .find("physics.shifting: not yet in an axisymmetric scene"),
            std::string::npos);
  // The line of the file's key.
  EXPECT_EQ(
      error_of({}, replace_once(base, "walls = [\"bottom\", \"right\"]", "walls = [\"tank\"]"))
          .rfind("a.toml:13: domain.walls:", 0),
      0u);
}

TEST(Axisymmetric, PipeWallHasOneRowPerLatticeRowOfItsPeriod) {
  // The pipe's wall along a periodic axis: one R-particle per row of the period (20 at d0 = 50 um
  // over 1 mm). The row at y_max is y_min's periodic image; generated too it doubled the wall
  // there, and the pipe's largest error was 2.6 % of v0 instead of 0.48 %.
  const Layout L = make_layout(load_scene(case_path("pipe_poiseuille"), {}));
  long r_particles = 0;
  for (const Kind k : L.walls.kind) r_particles += k == Kind::WallR;
  EXPECT_EQ(r_particles, 20);
}
