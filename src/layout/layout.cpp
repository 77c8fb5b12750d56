// Lattice generators for fluid bodies and walls (MODEL.md sections 3 and 5).
//
// One lattice serves everything: columns at x = (i + 1/2) d0 (symmetric about x = 0, so a
// symmetry plane at x = 0 mirrors columns onto columns) and rows at y = y_min + j d0 (the bottom
// wall's R-row is row 0). Side walls are snapped to columns and the lid to a row, so that fluid,
// R- and I-particles together form one uniform lattice with no gap or overlap at any wall.
#include "crownsph/layout/layout.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include "crownsph/error.hpp"

namespace crownsph {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double column(long i, double d0) {
  return (static_cast<double>(i) + 0.5) * d0;
}
long column_index(double x, double d0) {
  return std::lround(x / d0 - 0.5);
}

WallLines snap_walls(const Scene& s) {
  const auto& d = s.domain;
  WallLines w{-kInf, kInf, -kInf, kInf};
  if (d.wall_left) w.left = column(column_index(d.x_min, s.d0), s.d0);
  if (d.wall_right) w.right = column(column_index(d.x_max, s.d0), s.d0);
  if (d.wall_bottom) w.bottom = d.y_min;
  if (d.wall_top) w.top = d.y_min + std::round((d.y_max - d.y_min) / s.d0) * s.d0;
  return w;
}

// True when (x, y) lies at least d0 (less rounding) inside every wall.
bool clear_of_walls(const WallLines& w, double x, double y, double d0) {
  const double e = 1e-9 * d0;
  return x >= w.left + d0 - e && x <= w.right - d0 + e && y >= w.bottom + d0 - e &&
         y <= w.top - d0 + e;
}

struct LatticeFill {  // lattice points taken by film and blocks, to reject overlaps
  std::set<std::pair<long, long>> taken;
};

void add_fluid(FluidSet& f, double x, double y, double u, double v, double rho) {
  f.x.push_back(x);
  f.y.push_back(y);
  f.u.push_back(u);
  f.v.push_back(v);
  f.rho.push_back(rho);
}

// Lattice points of the rectangle (x0, x1) x (y0, y1] that are clear of walls.
template <class Emit>
void for_lattice_rect(const Scene& s, const WallLines& w, double x0, double x1, double y0,
                      double y1, Emit&& emit) {
  const double d0 = s.d0, e = 1e-9 * d0;
  const long i0 = static_cast<long>(std::floor(x0 / d0 - 0.5)),
             i1 = static_cast<long>(std::ceil(x1 / d0));
  const long j0 = static_cast<long>(std::floor((y0 - s.domain.y_min) / d0));
  const long j1 = static_cast<long>(std::ceil((y1 - s.domain.y_min) / d0));
  for (long j = j0; j <= j1; ++j) {
    const double y = s.domain.y_min + static_cast<double>(j) * d0;
    if (y <= y0 + e || y > y1 + e) continue;
    for (long i = i0; i <= i1; ++i) {
      const double x = column(i, d0);
      if (x <= x0 + e || x >= x1 - e) continue;
      if (s.domain.symmetry_plane && x < 0) continue;
      if (clear_of_walls(w, x, y, d0)) emit(i, j, x, y);
    }
  }
}

double hydrostatic_rho(const Scene& s, double surface, double y) {
  const auto& f = s.fluid;
  if (!s.physics.gravity) return f.rho0;
  return f.rho0 + f.rho0 * std::abs(f.gravity) * (surface - y) / (f.c * f.c);  // MODEL.md section 5
}

double fluid_x_lo(const Scene& s) {
  return s.domain.symmetry_plane ? 0.0 : s.domain.x_min;
}

void make_film(const Scene& s, const WallLines& w, FluidSet& f, LatticeFill& fill) {
  if (!s.film.present) return;
  const double surface = s.domain.y_min + s.film.thickness;
  const double top_row = s.domain.y_min + std::round(s.film.thickness / s.d0) * s.d0;
  for_lattice_rect(s, w, fluid_x_lo(s) - s.d0, s.domain.x_max + s.d0, s.domain.y_min, top_row,
                   [&](long i, long j, double x, double y) {
                     if (x < s.domain.x_min || x > s.domain.x_max) return;
                     fill.taken.insert({i, j});
                     add_fluid(f, x, y, 0.0, 0.0, hydrostatic_rho(s, surface, y));
                   });
}

void make_blocks(const Scene& s, const WallLines& w, FluidSet& f, LatticeFill& fill) {
  for (const auto& b : s.blocks) {
    const double x0 = b.corner[0], y0 = b.corner[1], x1 = x0 + b.size[0], y1 = y0 + b.size[1];
    std::size_t added = 0;
    for_lattice_rect(s, w, x0, x1, y0, y1, [&](long i, long j, double x, double y) {
      if (!fill.taken.insert({i, j}).second)
        throw InputError(s.file, b.line, "block", "block overlaps the film or another block");
      if (b.taylor_green > 0) {
        const double k = 2 * std::numbers::pi / b.size[0], U = b.taylor_green;
        const double X = k * (x - x0), Y = k * (y - y0);
        const double p = 0.25 * s.fluid.rho0 * U * U * (std::cos(2 * X) + std::cos(2 * Y));
        add_fluid(f, x, y, U * std::sin(X) * std::cos(Y), -U * std::cos(X) * std::sin(Y),
                  s.fluid.rho0 + p / (s.fluid.c * s.fluid.c));
      } else {
        add_fluid(f, x, y, b.velocity[0], b.velocity[1],
                  b.hydrostatic ? hydrostatic_rho(s, y1, y) : s.fluid.rho0);
      }
      ++added;
    });
    if (added == 0)
      throw InputError(s.file, b.line, "block", "block holds no lattice point (smaller than d0?)");
  }
}

// The drop's own lattice is centred on the drop, so it is symmetric about its centre.
void make_drop(const Scene& s, FluidSet& f) {
  if (!s.drop.present) return;
  const auto& d = s.drop;
  const double R = 0.5 * d.diameter, d0 = s.d0;
  const long n = static_cast<long>(std::ceil(R / d0)) + 1;
  const auto& g = d.velocity_gradient;
  for (long j = -n; j < n; ++j) {
    for (long i = -n; i < n; ++i) {
      const double dx = (static_cast<double>(i) + 0.5) * d0,
                   dy = (static_cast<double>(j) + 0.5) * d0;
      if (dx * dx + dy * dy >= R * R) continue;
      const double x = d.center[0] + dx, y = d.center[1] + dy;
      if (s.domain.symmetry_plane && x < 0) continue;
      const double p = d.center_pressure * (1.0 - (dx * dx + dy * dy) / (R * R));
      add_fluid(f, x, y, d.velocity[0] + g[0] * dx + g[1] * dy,
                d.velocity[1] + g[2] * dx + g[3] * dy, s.fluid.rho0 + p / (s.fluid.c * s.fluid.c));
    }
  }
}

// Walls: every lattice point behind an enabled wall, out to `rows` spacings. The foot of a
// point is the nearest point of the fluid region (a wall line, or a corner); a point that is
// its own foot is an R-particle, the others are I-particles extrapolating through their foot.
void make_walls(const Scene& s, const WallLines& w, int rows, WallSet& ws) {
  const auto& d = s.domain;
  const double d0 = s.d0, e = 1e-9 * d0, depth = rows * d0;
  if (!(d.wall_bottom || d.wall_top || d.wall_left || d.wall_right)) return;
  const double x_lo = d.wall_left ? w.left - depth : fluid_x_lo(s);
  const double x_hi = d.wall_right ? w.right + depth : d.x_max;
  const double y_lo = d.wall_bottom ? w.bottom - depth : d.y_min;
  const double y_hi = d.wall_top ? w.top + depth : d.y_max;
  std::map<std::pair<long, long>, int> r_index;
  struct Pending {
    double x, y, fx, fy;
  };
  std::vector<Pending> behind;
  const long i0 = column_index(x_lo, d0) - 1, i1 = column_index(x_hi, d0) + 1;
  const long j0 = std::lround((y_lo - d.y_min) / d0) - 1,
             j1 = std::lround((y_hi - d.y_min) / d0) + 1;
  for (long j = j0; j <= j1; ++j) {
    const double y = d.y_min + static_cast<double>(j) * d0;
    if (y < y_lo - e || y > y_hi + e) continue;
    if (d.periodic_y && y > d.y_max - 0.5 * d0) continue;  // the row at y_max is y_min's image
    for (long i = i0; i <= i1; ++i) {
      const double x = column(i, d0);
      if (x < x_lo - e || x > x_hi + e || (d.symmetry_plane && x < 0)) continue;
      const bool is_wall =
          y <= w.bottom + e || y >= w.top - e || x <= w.left + e || x >= w.right - e;
      if (!is_wall) continue;
      const double fx = std::clamp(x, w.left, w.right), fy = std::clamp(y, w.bottom, w.top);
      if (std::abs(fx - x) < e && std::abs(fy - y) < e) {
        r_index[{i, j}] = static_cast<int>(ws.size());
        ws.x.push_back(x);
        ws.y.push_back(y);
        ws.kind.push_back(Kind::WallR);
        const auto& vel = y <= w.bottom + e ? d.bottom_velocity
                          : y >= w.top - e  ? d.top_velocity
                          : x <= w.left + e ? d.left_velocity
                                            : d.right_velocity;
        ws.u.push_back(vel[0]);
        ws.v.push_back(vel[1]);
        ws.foot.push_back(static_cast<int>(ws.size()) - 1);
        ws.probe_x.push_back(x);
        ws.probe_y.push_back(y);
        ws.ratio.push_back(0.0);
      } else {
        behind.push_back({x, y, fx, fy});
      }
    }
  }
  for (const auto& p : behind) {
    const auto it = r_index.find({column_index(p.fx, d0), std::lround((p.fy - d.y_min) / d0)});
    if (it == r_index.end()) continue;  // behind an open end of a wall: no foot, not needed
    const double nx = p.fx - p.x, ny = p.fy - p.y, dist = std::hypot(nx, ny);
    ws.x.push_back(p.x);
    ws.y.push_back(p.y);
    ws.kind.push_back(Kind::WallI);
    ws.foot.push_back(it->second);
    ws.probe_x.push_back(p.fx + d0 * nx / dist);  // d_F = d0 inside the fluid
    ws.probe_y.push_back(p.fy + d0 * ny / dist);
    ws.ratio.push_back(dist / d0);
    // The wall velocity it extrapolates through: its foot's, less the part along its own normal
    // (from it to its probe), since a wall never moves along its normal. On a straight wall the
    // foot's velocity is already tangential; at a corner the foot is shared, and the lid's corner
    // R-particle carries the lid's velocity, which the side wall's I-rows beside the lid would
    // otherwise extrapolate as a wall leaving the fluid at U (docs/model.md).
    const double mx = ws.probe_x.back() - p.x, my = ws.probe_y.back() - p.y;
    const double fu = ws.u[static_cast<std::size_t>(it->second)],
                 fv = ws.v[static_cast<std::size_t>(it->second)];
    const double along = (fu * mx + fv * my) / (mx * mx + my * my);
    ws.u.push_back(fu - along * mx);
    ws.v.push_back(fv - along * my);
  }
  ws.mass = s.fluid.rho0 * d0 * d0;
}

}  // namespace

Layout make_layout(const Scene& s) {
  Layout L;
  L.d0 = s.d0;
  L.h = s.h_over_d0 * s.d0;
  L.symmetry_plane = s.domain.symmetry_plane;
  L.axisymmetric = s.domain.axisymmetric;
  L.ghosts = {s.domain.symmetry_plane, s.domain.axisymmetric, s.domain.periodic_x,
              s.domain.periodic_y,     s.domain.x_min,        s.domain.x_max,
              s.domain.y_min,          s.domain.y_max};
  L.wall_rows = static_cast<int>(std::ceil(2.0 * L.h / s.d0 - 1e-9));
  L.lines = snap_walls(s);
  LatticeFill fill;
  make_film(s, L.lines, L.fluid, fill);
  make_blocks(s, L.lines, L.fluid, fill);
  make_drop(s, L.fluid);
  L.fluid.mass = s.fluid.rho0 * s.d0 * s.d0;
  make_walls(s, L.lines, L.wall_rows, L.walls);
  const auto& d = s.domain;
  // A wall side of the domain lies at the wall line plus the wall's depth: a particle that
  // crosses into the wall rows is counted (count_past_walls), one beyond them is lost.
  const double depth = L.wall_rows * s.d0;
  L.domain = {d.wall_left ? L.lines.left - depth : (L.symmetry_plane ? -d.x_max : d.x_min),
              d.wall_right ? L.lines.right + depth : d.x_max,
              d.wall_bottom ? L.lines.bottom - depth : d.y_min,
              d.wall_top ? L.lines.top + depth : d.y_max};
  const double margin = (L.wall_rows + 1) * s.d0 + 2.0 * L.h;
  L.search_box = {L.domain.x_min - margin, L.domain.x_max + margin, L.domain.y_min - margin,
                  L.domain.y_max + margin};
  const auto total = static_cast<long>(L.fluid.size() + L.walls.size());
  if (total > s.limits.max_particles)
    s.fail("limits.max_particles", std::to_string(total) + " particles exceed the limit " +
                                       std::to_string(s.limits.max_particles));
  return L;
}

}  // namespace crownsph
