#pragma once
// Per-frame diagnostics and blow-up detection on a fluid state (layout of rhs.hpp).
#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "crownsph/analysis/crown.hpp"
#include "crownsph/analysis/measures.hpp"
#include "crownsph/layout/layout.hpp"

namespace crownsph {

// What the diagnostics need of a scene, and which measures its output.measures asks for.
struct DiagnosticsSpec {
  double rho0 = 1000, c = 0;  // [kg/m^3], [m/s]: p = c^2 (rho - rho0), (1)
  double gx = 0, gy = 0;      // body force [m/s^2] (0 with gravity off)
  bool crown = false, drop = false, sheet = false;
  double film_level = 0;      // crown: the undisturbed film surface [m]
  double bottom = -INFINITY;  // crown: the bottom wall [m]
};

struct DiagnosticsRow {
  double t, dt;
  long step;
  std::size_t n_fluid;
  double mass, kinetic, potential, max_density_dev;
  // [kg/s] (per metre of depth): x of the particles held (the half x > 0 with a symmetry plane,
  // where the whole domain's is 0), y of the whole domain
  double momentum_x, momentum_y;
  std::size_t past_walls;
  double wall_clearance;  // [m] (wall_clearance in layout.hpp)
  double wall_time;
  std::size_t isolated = 0;  // fluid particles with no fluid neighbour within 2h (count_isolated)
  DiagnosticsSpec measured;  // which of the measures below were taken
  CrownMetrics crown;
  DropMeasures drop;
  SheetMeasures sheet;
};

// diagnostics.csv's header and one row (docs/running.md lists the columns with their units:
// compare/ reads them by name).
std::string diagnostics_csv_header(bool axisymmetric = false);
std::string diagnostics_csv_row(const DiagnosticsRow& r);

// The potential energy is -m g.r; on a periodic axis the positions are unwrapped, so it counts
// the work a body force along it did.
DiagnosticsRow diagnose(const Layout& layout, const double* y, const DiagnosticsSpec& spec);

// Fluid particles with no other fluid particle within `reach` [m] (2h in the diagnostics): flung
// out or torn off alone. With a symmetry plane a particle's own image counts as a neighbour;
// images across a periodic side do not (a particle alone at a periodic side is counted).
std::size_t count_isolated(const Layout& layout, const double* x, const double* y, std::size_t n,
                           double reach);

// The first thing wrong with the state, or nothing: a non-finite value, a density deviation
// beyond max_dev, or a fluid particle outside the domain. Names the particle and its place: by
// ids[i] where given (a process's share of a run names particles by their global number).
std::optional<std::string> find_blow_up(const Layout& layout, const double* y, double rho0,
                                        double max_dev,
                                        const std::vector<std::size_t>* ids = nullptr);

}  // namespace crownsph
