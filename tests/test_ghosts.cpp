// Ghosts (ghosts.hpp): periodic images give every particle of a periodic box the neighbourhood
// it would have inside an infinite lattice; a particle that crosses a periodic side neither
// looks like a huge move to the Verlet lists nor changes f.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "crownsph/analysis/state_diff.hpp"
#include "crownsph/error.hpp"
#include "crownsph/layout/layout.hpp"
#include "crownsph/parallel/decomposition.hpp"
#include "crownsph/rhs/rhs.hpp"
#include "crownsph/scene/scene.hpp"

using namespace crownsph;

namespace {

constexpr double kL = 0.016, kD0 = 1e-3;  // a 16 x 16 box of liquid

// Water-like liquid filling [x0, x1] x [y0, y1], every term but surface tension and gravity on.
std::string scene(double x0, double x1, double y0, double y1, const std::string& periodic) {
  auto f = [](double v) { return std::to_string(v); };
  return "[fluid]\nrho0 = 1000.0\nmu = 0.5\nc = 10.0\n"
         "[[block]]\ncorner = [" +
         f(x0) + ", " + f(y0) + "]\nsize = [" + f(x1 - x0) + ", " + f(y1 - y0) +
         "]\nhydrostatic = false\n[domain]\nx_min = " + f(x0) + "\nx_max = " + f(x1) +
         "\ny_min = " + f(y0) + "\ny_max = " + f(y1) + "\n" + periodic +
         "[resolution]\nd0 = " + f(kD0) +
         "\n[physics]\ngravity = false\n[output]\nend_time = 1e-3\n";
}

// A smooth field of period L in x and y: a Taylor-Green vortex, with a density wave.
void fill_state(const FluidSet& fl, std::vector<double>& y) {
  const std::size_t n = fl.size();
  const double k = 2 * std::numbers::pi / kL;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = fl.x[i], yy = fl.y[i];
    y[i] = x;
    y[n + i] = yy;
    y[2 * n + i] = 0.3 * std::sin(k * x) * std::cos(k * yy);
    y[3 * n + i] = -0.3 * std::cos(k * x) * std::sin(k * yy);
    y[4 * n + i] = 1000.0 * (1.0 + 0.002 * std::cos(k * x + 2 * k * yy));
  }
}

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

}  // namespace

// The periodic box against the middle tile of a 3 x 3 tiling without periodic sides: the tile's
// particles lie 16 d0 (over 5 supports) inside, so they see what an infinite lattice shows.
// Same physics, other summation order: equal to rounding.
TEST(Ghosts, PeriodicBoxSeesTheInfiniteLattice) {
  const Scene sp = load_scene_text(scene(0, kL, 0, kL, "periodic = [\"x\", \"y\"]\n"), "p.toml");
  const Scene st = load_scene_text(scene(-kL, 2 * kL, -kL, 2 * kL, ""), "t.toml");
  const Layout lp = make_layout(sp), lt = make_layout(st);
  ASSERT_EQ(lp.fluid.size(), 256u);
  ASSERT_EQ(lt.fluid.size(), 9 * 256u);
  RightHandSide fp(sp, lp), ft(st, lt);
  std::vector<double> yp(fp.state_size()), dp(yp.size()), yt(ft.state_size()), dt(yt.size());
  fill_state(lp.fluid, yp);
  fill_state(lt.fluid, yt);
  fp.evaluate(0, yp.data(), dp.data());
  ft.evaluate(0, yt.data(), dt.data());
  std::map<std::pair<long, long>, std::size_t> at;  // lattice cell -> tiling index
  for (std::size_t i = 0; i < lt.fluid.size(); ++i)
    at[{std::lround(lt.fluid.x[i] / kD0 * 2), std::lround(lt.fluid.y[i] / kD0 * 2)}] = i;
  const std::size_t np = lp.fluid.size(), nt = lt.fluid.size();
  const double scale_a = max_abs(dp), worst_allowed = 1e-10;
  double worst = 0;
  for (std::size_t i = 0; i < np; ++i) {
    const auto it =
        at.find({std::lround(lp.fluid.x[i] / kD0 * 2), std::lround(lp.fluid.y[i] / kD0 * 2)});
    ASSERT_NE(it, at.end());
    const std::size_t j = it->second;
    for (int b = 0; b < 5; ++b) worst = std::max(worst, std::abs(dp[b * np + i] - dt[b * nt + j]));
  }
  EXPECT_GT(scale_a, 1.0);  // the field does drive the particles
  EXPECT_LT(worst / scale_a, worst_allowed);

  // The control: the same box without periodic sides is far off at its edges.
  const Scene so = load_scene_text(scene(0, kL, 0, kL, ""), "o.toml");
  const Layout lo = make_layout(so);
  RightHandSide fo(so, lo);
  std::vector<double> dopen(dp.size());
  fo.evaluate(0, yp.data(), dopen.data());
  double off = 0;
  for (std::size_t k = 0; k < dp.size(); ++k) off = std::max(off, std::abs(dopen[k] - dp[k]));
  EXPECT_GT(off / scale_a, 0.1);
}

// A state whose positions hold whole periods (a particle that left through one side, as the
// integrator's state keeps it) gives the f of the wrapped state, to rounding. And a particle
// that crosses a side by less than half the skin does not trigger a rebuild.
TEST(Ghosts, WrappedParticlesChangeNothing) {
  const Scene s = load_scene_text(scene(0, kL, 0, kL, "periodic = [\"x\", \"y\"]\n"), "p.toml");
  const Layout L = make_layout(s);
  const std::size_t n = L.fluid.size();
  RightHandSide a(s, L);
  std::vector<double> y(a.state_size()), d0(y.size()), d1(y.size());
  fill_state(L.fluid, y);
  a.evaluate(0, y.data(), d0.data());
  std::vector<double> unwrapped = y;
  for (std::size_t i = 0; i < n; i += 3) unwrapped[i] += (i % 2 ? kL : -2 * kL);
  for (std::size_t i = 1; i < n; i += 5) unwrapped[n + i] += kL;
  RightHandSide b(s, L);
  b.evaluate(0, unwrapped.data(), d1.data());
  double worst = 0;
  for (std::size_t k = 0; k < d0.size(); ++k) worst = std::max(worst, std::abs(d0[k] - d1[k]));
  EXPECT_LT(worst / max_abs(d0), 1e-10);

  // Every particle moves 0.1 h to the right: the right-hand column crosses x_max.
  std::vector<double> moved = y;
  for (std::size_t i = 0; i < n; ++i) moved[i] += 0.1 * L.h;
  const long before = a.rebuilds();
  a.evaluate(0, moved.data(), d1.data());
  EXPECT_EQ(a.rebuilds(), before) << "a crossing within the skin is no huge move";
  RightHandSide fresh(s, L);
  std::vector<double> d2(y.size());
  fresh.evaluate(0, moved.data(), d2.data());
  worst = 0;
  for (std::size_t k = 0; k < d1.size(); ++k) worst = std::max(worst, std::abs(d1[k] - d2[k]));
  EXPECT_LT(worst / max_abs(d2), 1e-10);
}

TEST(Ghosts, BadPeriodicInput) {
  auto error_of = [](const std::string& text) {
    try {
      load_scene_text(text, "t.toml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string ok = scene(0, kL, 0, kL, "periodic = [\"x\"]\n");
  EXPECT_EQ(error_of(ok), "(no error)");
  EXPECT_NE(error_of(scene(0, kL, 0, kL, "periodic = [\"x\"]\nwalls = [\"left\"]\n"))
                .find("domain.periodic: a periodic x has no side walls"),
            std::string::npos);
  EXPECT_NE(error_of(scene(0, kL, 0, kL, "periodic = [\"y\"]\nwalls = [\"bottom\"]\n"))
                .find("domain.periodic: a periodic y has no bottom or top wall"),
            std::string::npos);
  EXPECT_NE(error_of(scene(0, kL, 0, kL, "periodic = [\"x\"]\nsymmetry_plane = true\n"))
                .find("domain.periodic: a periodic x and a symmetry plane exclude each other"),
            std::string::npos);
  // Two supports are 6 d0 at h = 1.5 d0: a 5 d0 box is too short.
  EXPECT_NE(error_of(scene(0, 0.005, 0, kL, "periodic = [\"x\"]\n"))
                .find("shorter than two kernel supports"),
            std::string::npos);
  EXPECT_NE(error_of(scene(0, 0.0165, 0, kL, "periodic = [\"x\"]\n")).find("whole multiples of d0"),
            std::string::npos);
  EXPECT_NE(error_of(scene(0, kL, 0, kL, "periodic = [\"z\"]\n")).find("'z' is not one of: x, y"),
            std::string::npos);
}

// A particle on a periodic side may be written at either side (runs over processes round it
// differently): `crownsph diff` compares positions by their nearest image.
TEST(Ghosts, DiffComparesPeriodicPositionsByTheirNearestImage) {
  Frame a;
  a.id = {0};
  a.kind = {0};
  a.x = {0.0}, a.y = {0.5}, a.u = {0}, a.v = {0}, a.rho = {1000}, a.p = {0};
  Frame b = a;
  b.x = {1.0 - 1e-12};  // the same place, one period away
  const double d0 = 0.01;
  EXPECT_NEAR(diff_frames(a, b, d0, 1, 1000).position.max, 1.0 / d0, 1e-9);  // no period
  EXPECT_NEAR(diff_frames(a, b, d0, 1, 1000, 1.0).position.max, 1e-12 / d0, 1e-12);
  b.y = {0.5 - 1.0 + 2e-12};  // and across a periodic y
  EXPECT_NEAR(diff_frames(a, b, d0, 1, 1000, 1.0, 1.0).position.max, std::hypot(1e-12, 2e-12) / d0,
              1e-12);
}

// On one process the decomposition is the whole layout: every fluid particle and wall, in order.
TEST(Ghosts, OneProcessOwnsEverything) {
  const Scene s = load_scene(std::string(CROWNSPH_SOURCE_DIR) + "/cases/dam_break.toml",
                             {"resolution.d0=0.05"});
  const Layout L = make_layout(s);
  std::vector<double> y(5 * L.fluid.size());
  pack_initial_state(L.fluid, y.data());
  const Decomposition d = decompose(L, y.data(), Communicator());
  ASSERT_EQ(d.fluid.size(), L.fluid.size());
  ASSERT_EQ(d.walls.size(), L.walls.size());
  EXPECT_DOUBLE_EQ(d.imbalance(), 1.0);
  const Layout local = local_layout(L, d, y.data());
  EXPECT_EQ(local.fluid.x, L.fluid.x);
  EXPECT_EQ(local.walls.foot, L.walls.foot);
  EXPECT_EQ(local_part(y.data(), d), y);
  EXPECT_EQ(slab_overshoot(y.data(), d, L.ghosts, Communicator()), 0.0);
}
