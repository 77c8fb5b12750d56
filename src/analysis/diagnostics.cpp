#include "crownsph/analysis/diagnostics.hpp"

#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

#include "crownsph/neighbours/neighbours.hpp"
#include "crownsph/walls/walls.hpp"

namespace crownsph {

namespace {

CrownMetrics crown_of(const Layout& L, const double* y, const DiagnosticsSpec& spec) {
  const std::size_t n = L.fluid.size();
  CrownInput ci{y, y + n, n, L.d0, spec.film_level, L.symmetry_plane};
  ci.bottom = spec.bottom;
  ci.domain = L.domain;
  return measure_crown(ci);
}

}  // namespace

DiagnosticsRow diagnose(const Layout& L, const double* y, const DiagnosticsSpec& spec) {
  const std::size_t n = L.fluid.size();
  DiagnosticsRow r{};
  r.n_fluid = n;
  double mass = 0, ke = 0, pe = 0, dev = 0, px = 0, py = 0;
  for (std::size_t i = 0; i < n; ++i) {
    // A ring's mass in an axisymmetric scene (layout.hpp), else the planar particle's [kg/m].
    const double m =
        L.axisymmetric ? 2.0 * std::numbers::pi * L.fluid.x[i] * L.fluid.mass : L.fluid.mass;
    const double u = y[2 * n + i], v = y[3 * n + i];
    if (L.axisymmetric) mass += m;
    ke += 0.5 * m * (u * u + v * v);
    pe += -m * (spec.gx * y[i] + spec.gy * y[n + i]);  // g < 0 points down: PE = m |g| y
    px += m * u, py += m * v;
    dev = std::max(dev, std::abs(y[4 * n + i] / spec.rho0 - 1.0));
  }
  // The mirror's half counts in a planar scene with a symmetry plane; an axisymmetric scene's
  // mirror is the same rings, whose radial momenta cancel.
  const double k = L.symmetry_plane && !L.axisymmetric ? 2.0 : 1.0;
  r.mass = L.axisymmetric ? mass : L.fluid.mass * static_cast<double>(n) * k;
  r.kinetic = k * ke;
  r.potential = k * pe;
  r.momentum_x = L.axisymmetric ? 0.0 : px;
  r.momentum_y = k * py;
  r.max_density_dev = dev;
  r.past_walls = count_past_walls(L.lines, y, y + n, n);
  r.wall_clearance = wall_clearance(L.lines, y, y + n, n);
  r.isolated = count_isolated(L, y, y + n, n, 2.0 * L.h);
  r.measured = spec;
  if (spec.crown) r.crown = crown_of(L, y, spec);
  if (spec.drop || spec.sheet) {
    std::vector<double> p(n);  // (1) of the state's densities, as the frame's p
    for (std::size_t i = 0; i < n; ++i) p[i] = spec.c * spec.c * (y[4 * n + i] - spec.rho0);
    const FluidView f{y, y + n, y + 2 * n, y + 3 * n, p.data(), n, L.d0, L.symmetry_plane};
    if (spec.drop) r.drop = measure_drop(f);
    if (spec.sheet) r.sheet = measure_sheet(f);
  }
  return r;
}

std::size_t count_isolated(const Layout& L, const double* x, const double* y, std::size_t n,
                           double reach) {
  const Box& d = L.domain;
  CellList cells;
  cells.build(x, y, n, {d.x_min - reach, d.x_max + reach, d.y_min - reach, d.y_max + reach}, reach);
  const double r2 = reach * reach;
  std::size_t alone = 0;
  for (std::size_t i = 0; i < n; ++i) {
    bool near = L.symmetry_plane && 2.0 * std::abs(x[i]) < reach;  // its image, across x = 0
    if (!near)
      cells.for_each_candidate(x[i], y[i], [&](std::uint32_t j) {
        const double dx = x[i] - x[j], dy = y[i] - y[j];
        near = near || (j != i && dx * dx + dy * dy < r2);
      });
    alone += near ? 0 : 1;
  }
  return alone;
}

namespace {
// Where the particle that passes the density limit is within 2h of a wall line, say so: liquid
// that strikes a wall at speed V is compressed by about V/c (the water hammer, more at the
// contact's edge), so a fast splash droplet reaching a side wall can pass the limit without any
// instability (case 2 at D/80: a droplet at 7.2 m/s, c = 102 m/s, reached 0.106).
std::string near_wall(const Layout& L, double x, double y) {
  const auto [gap, side] = nearest_wall_line(L.lines, x, y);
  if (!(gap < 2.0 * L.h)) return {};
  std::ostringstream s;
  s << "; it is " << std::setprecision(3) << gap / L.d0 << " d0 from the " << side
    << " wall line, and liquid striking a wall at speed V is compressed by about V/c: if a "
       "droplet or jet hit the wall there, widen the domain or raise the limit";
  return s.str();
}
}  // namespace

std::optional<std::string> find_blow_up(const Layout& L, const double* y, double rho0,
                                        double max_dev, const std::vector<std::size_t>* ids) {
  const std::size_t n = L.fluid.size();
  auto where = [&](std::size_t i) {
    std::ostringstream s;
    s << "fluid particle " << (ids ? (*ids)[i] : i) << " at (" << y[i] << ", " << y[n + i] << ") m";
    return s.str();
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (int f = 0; f < 5; ++f) {
      if (!std::isfinite(y[f * n + i])) {
        static const char* names[] = {"x", "y", "u", "v", "rho"};
        return where(i) + ": non-finite " + names[f];
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double d = std::abs(y[4 * n + i] / rho0 - 1.0);
    if (d > max_dev) {
      std::ostringstream s;
      s << where(i) << ": density deviation |rho/rho0 - 1| = " << d
        << " exceeds limits.max_density_deviation = " << max_dev << near_wall(L, y[i], y[n + i]);
      return s.str();
    }
  }
  // On a periodic axis the state holds unwrapped positions: no side to leave through.
  const Box& b = L.domain;
  const bool px = L.ghosts.periodic_x, py = L.ghosts.periodic_y;
  for (std::size_t i = 0; i < n; ++i) {
    const bool in_x = px || (y[i] >= b.x_min && y[i] <= b.x_max);
    const bool in_y = py || (y[n + i] >= b.y_min && y[n + i] <= b.y_max);
    if (!(in_x && in_y)) return where(i) + ": left the domain";
  }
  return std::nullopt;
}

}  // namespace crownsph

namespace crownsph {

std::string diagnostics_csv_header(bool axisymmetric) {
  // An axisymmetric run's rings: the whole body's mass, energies and axial momentum.
  const std::string m = axisymmetric ? "mass [kg],kinetic_energy [J],potential_energy [J],"
                                     : "mass [kg/m],kinetic_energy [J/m],potential_energy [J/m],";
  const std::string p = axisymmetric ? "momentum_x [kg m/s],momentum_y [kg m/s],"
                                     : "momentum_x [kg/s],momentum_y [kg/s],";
  return "t [s],step,dt [s],n_fluid," + m +
         "max_density_deviation [-],fluid_past_walls,wall_clearance [m],wall_time [s],"
         "crown_outer [m],crown_inner [m],crown_full_width [m],crown_half_width [m],crown_height "
         "[m],cavity_depth [m],droplets,"
         "droplet_sizes [particles],isolated_particles," +
         p +
         "crown_rim_thickness [m],crown_wall_angle [deg],drop_pressure_inside [Pa],"
         "drop_radius_max [m],drop_speed_median [m/s],drop_deformation [-],sheet_end [m],"
         "sheet_rim_inner [m],"
         "sheet_rim_centre [m],sheet_thickness [m],sheet_momentum_ahead [-]\n";
}

namespace {

// Blank where not measured (a measure off, or NaN in this frame).
void fields(std::ostringstream& row, bool on, std::initializer_list<double> values) {
  for (double v : values) {
    row << ',';
    if (on && std::isfinite(v)) row << v;
  }
}

}  // namespace

std::string diagnostics_csv_row(const DiagnosticsRow& r) {
  std::ostringstream row;  // one record, appended whole
  row << std::setprecision(10) << r.t << ',' << r.step << ',' << r.dt << ',' << r.n_fluid << ','
      << r.mass << ',' << r.kinetic << ',' << r.potential << ',' << r.max_density_dev << ','
      << r.past_walls << ',';
  if (std::isfinite(r.wall_clearance)) row << r.wall_clearance;  // blank without walls
  row << ',' << r.wall_time;
  const auto& c = r.crown;
  const bool crown = r.measured.crown && c.crown;  // blank fields before the crown rises
  fields(row, crown,
         {c.outer_right, c.inner_right, c.full_width, c.half_width, c.height, c.cavity_depth});
  row << ',';
  if (r.measured.crown) row << c.droplets;
  row << ',';
  for (std::size_t k = 0; k < c.droplet_sizes.size(); ++k)
    row << (k > 0 ? " " : "") << c.droplet_sizes[k];
  row << ',' << r.isolated << ',' << r.momentum_x << ',' << r.momentum_y;
  fields(row, crown, {c.rim_thickness, c.wall_angle});
  fields(row, r.measured.drop,
         {r.drop.pressure_inside, r.drop.radius_max, r.drop.speed_median, r.drop.deformation});
  const auto& s = r.sheet;
  fields(row, r.measured.sheet, {s.end, s.rim_inner, s.rim_centre, s.thickness, s.momentum_ahead});
  row << '\n';
  return row.str();
}

}  // namespace crownsph
