// Lattice generators and wall rows (MODEL.md sections 3 and 5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "crownsph/analysis/diagnostics.hpp"
#include "crownsph/layout/layout.hpp"
#include "crownsph/scene/scene.hpp"

using namespace crownsph;

namespace {
const std::string kTank = R"([fluid]
rho0 = 1000.0
c = 20.0
[[block]]
corner = [0.0, 0.0]
size = [0.1, 0.05]
[domain]
x_min = 0.0
x_max = 0.1
y_max = 0.1
walls = ["tank"]
[resolution]
d0 = 0.005
[output]
end_time = 0.1
)";

std::set<std::pair<long, long>> lattice_keys(const std::vector<double>& x,
                                             const std::vector<double>& y, double d0) {
  std::set<std::pair<long, long>> s;
  for (std::size_t i = 0; i < x.size(); ++i)
    s.insert({std::lround(x[i] / d0 - 0.5), std::lround(y[i] / d0)});
  return s;
}
}  // namespace

TEST(Layout, BlockCountsSpacingMassAndHydrostaticDensity) {
  const Scene s = load_scene_text(kTank, "tank.toml");
  const Layout L = make_layout(s);
  const double d0 = 0.005;
  // Columns strictly inside the side walls (snapped to x = -d0/2 and 0.1 + d0/2... see
  // layout.cpp), rows y = d0 .. 0.05: 20 columns x 10 rows.
  EXPECT_EQ(L.fluid.size(), 20u * 10u);
  EXPECT_DOUBLE_EQ(L.fluid.mass, 1000.0 * d0 * d0);
  for (std::size_t i = 0; i < L.fluid.size(); ++i) {
    // On the lattice: x = (i + 1/2) d0, y = j d0.
    EXPECT_NEAR(std::remainder(L.fluid.x[i] / d0 - 0.5, 1.0), 0.0, 1e-9);
    EXPECT_NEAR(std::remainder(L.fluid.y[i] / d0, 1.0), 0.0, 1e-9);
    const double expect = 1000.0 + 1000.0 * 9.81 * (0.05 - L.fluid.y[i]) / (20.0 * 20.0);
    EXPECT_NEAR(L.fluid.rho[i], expect, 1e-9);
  }
  EXPECT_EQ(lattice_keys(L.fluid.x, L.fluid.y, d0).size(), L.fluid.size()) << "no double particles";
}

TEST(Layout, WallRowsReachTheSupportWithNoGapAtCorners) {
  const Scene s = load_scene_text(kTank, "tank.toml");
  const Layout L = make_layout(s);
  const double d0 = 0.005;
  ASSERT_EQ(L.wall_rows, 3);  // ceil(2h/d0) = ceil(3)
  // Fluid and walls together: every lattice point of the tank's outer box below the lid level
  // (y <= 0.1 + 3 d0) is taken exactly once, or is in the open fluid region.
  auto walls = lattice_keys(L.walls.x, L.walls.y, d0);
  EXPECT_EQ(walls.size(), L.walls.size()) << "no double wall particles";
  const long left = std::lround(L.lines.left / d0 - 0.5),
             right = std::lround(L.lines.right / d0 - 0.5);
  for (long j = -3; j <= 20; ++j) {
    for (long i = left - 3; i <= right + 3; ++i) {
      const bool behind = j <= 0 || i <= left || i >= right;
      EXPECT_EQ(walls.count({i, j}) == 1, behind) << "lattice point " << i << "," << j;
    }
  }
  // Every I-particle extrapolates through an R-particle at distance ratio*d0, probe d0 inside.
  for (std::size_t k = 0; k < L.walls.size(); ++k) {
    if (L.walls.kind[k] != Kind::WallI) continue;
    const int r = L.walls.foot[k];
    ASSERT_EQ(L.walls.kind[r], Kind::WallR);
    const double dI = std::hypot(L.walls.x[k] - L.walls.x[r], L.walls.y[k] - L.walls.y[r]);
    const double dF =
        std::hypot(L.walls.probe_x[k] - L.walls.x[r], L.walls.probe_y[k] - L.walls.y[r]);
    EXPECT_NEAR(dI / d0, L.walls.ratio[k], 1e-9);
    EXPECT_NEAR(dF, d0, 1e-12);
    EXPECT_LE(dI, 3 * std::sqrt(2.0) * d0 + 1e-12);
  }
}

TEST(Layout, FilmAndDropOnTheirLattices) {
  const std::string text = R"([fluid]
rho0 = 1200.0
c = 100.0
[drop]
diameter = 4.2e-3
speed = 5.0
[film]
thickness = 2.1e-3
[domain]
x_min = 0.0
x_max = 0.02
y_max = 0.02
walls = ["bottom"]
symmetry_plane = true
[resolution]
d0 = 2.1e-4
[output]
end_time = 1e-3
)";
  const Scene s = load_scene_text(text, "f.toml");
  const Layout L = make_layout(s);
  const double d0 = 2.1e-4;
  std::size_t film = 0, drop = 0;
  for (std::size_t i = 0; i < L.fluid.size(); ++i) {
    EXPECT_GT(L.fluid.x[i], 0.0);  // half domain
    (L.fluid.v[i] < 0 ? drop : film)++;
    if (L.fluid.v[i] < 0) {
      EXPECT_DOUBLE_EQ(L.fluid.rho[i], 1200.0);
    }
  }
  // Film: 10 rows x columns (i + 1/2) d0 < 0.02 -> 95 columns.
  EXPECT_EQ(film, 10u * 95u);
  // Half drop: lattice points of a circle of radius 10 d0 centred on a cell corner: 316/2.
  EXPECT_EQ(drop, 158u);
  const double lowest_drop = s.drop.center[1] - 0.5 * s.drop.diameter;
  EXPECT_NEAR(lowest_drop, 10 * d0 + d0, 1e-12);  // one spacing above the top film row
}

// Flung particles (issue 18's check): a fluid particle with no other fluid particle within 2h.
// On the tank's lattice (d0 spacing, 2h = 3 d0) there is none. One particle moved 10 d0 above
// the block is alone; with a symmetry plane, one within h of the plane has its own image.
TEST(Layout, IsolatedParticlesHaveNoFluidNeighbourWithinTwoH) {
  const Scene s = load_scene_text(kTank, "tank.toml");
  const Layout L = make_layout(s);
  std::vector<double> x = L.fluid.x, y = L.fluid.y;
  const std::size_t n = x.size();
  EXPECT_EQ(count_isolated(L, x.data(), y.data(), n, 2 * L.h), 0u);
  x[0] = 0.05, y[0] = 0.05 + 10 * L.d0;
  EXPECT_EQ(count_isolated(L, x.data(), y.data(), n, 2 * L.h), 1u);
  // Straight above a top-row particle k: alone at 2.1 h from it, not at 1.9 h.
  const std::size_t k =
      static_cast<std::size_t>(std::max_element(y.begin() + 1, y.end()) - y.begin());
  x[0] = x[k], y[0] = y[k] + 2.1 * L.h;
  EXPECT_EQ(count_isolated(L, x.data(), y.data(), n, 2 * L.h), 1u);
  y[0] = y[k] + 1.9 * L.h;
  EXPECT_EQ(count_isolated(L, x.data(), y.data(), n, 2 * L.h), 0u);
  Layout mirrored = L;
  mirrored.symmetry_plane = true;
  x[0] = 0.4 * L.h, y[0] = 0.09;  // near x = 0, far above the block: its image is 0.8 h away
  EXPECT_EQ(count_isolated(mirrored, x.data(), y.data(), n, 2 * L.h), 0u);
  EXPECT_EQ(count_isolated(L, x.data(), y.data(), n, 2 * L.h), 1u);
}

// A density beyond the limit near a wall names the wall (a splash droplet striking a side wall
// is compressed by about V/c, which can pass the limit with no instability); in the bulk not.
TEST(Layout, BlowUpNearAWallNamesTheWall) {
  const Scene s = load_scene_text(kTank, "tank.toml");
  const Layout L = make_layout(s);
  const std::size_t n = L.fluid.size();
  std::vector<double> y(5 * n, 0.0);
  std::copy(L.fluid.x.begin(), L.fluid.x.end(), y.begin());
  std::copy(L.fluid.y.begin(), L.fluid.y.end(), y.begin() + n);
  std::fill(y.begin() + 4 * n, y.end(), s.fluid.rho0);
  EXPECT_FALSE(find_blow_up(L, y.data(), s.fluid.rho0, 0.1).has_value());
  // The rightmost particle at the block's mid-height: one spacing in from the right wall line,
  // and far from the bottom one.
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(y[n + i] - 0.025) < 0.5 * L.d0 &&
        (std::abs(y[n + k] - 0.025) >= 0.5 * L.d0 || y[i] > y[k]))
      k = i;
  y[4 * n + k] = 1.2 * s.fluid.rho0;
  const auto at_wall = find_blow_up(L, y.data(), s.fluid.rho0, 0.1);
  ASSERT_TRUE(at_wall.has_value());
  EXPECT_NE(at_wall->find("density deviation"), std::string::npos) << *at_wall;
  EXPECT_NE(at_wall->find("from the right wall line"), std::string::npos) << *at_wall;
  y[4 * n + k] = s.fluid.rho0;
  // A particle in the block's middle, more than 2h from every wall line.
  std::size_t mid = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (std::hypot(y[i] - 0.05, y[n + i] - 0.025) < std::hypot(y[mid] - 0.05, y[n + mid] - 0.025))
      mid = i;
  y[4 * n + mid] = 0.8 * s.fluid.rho0;
  const auto inside = find_blow_up(L, y.data(), s.fluid.rho0, 0.1);
  ASSERT_TRUE(inside.has_value());
  EXPECT_EQ(inside->find("wall"), std::string::npos) << *inside;
}
