#pragma once
// Per-frame diagnostics and blow-up detection on a fluid state (layout of rhs.hpp).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "crownsph/analysis/crown.hpp"
#include "crownsph/layout/layout.hpp"

namespace crownsph {

struct DiagnosticsRow {
  double t, dt;
  long step;
  std::size_t n_fluid;
  double mass, kinetic, potential, max_density_dev;
  std::size_t past_walls;
  double wall_clearance;  // [m] (wall_clearance in layout.hpp)
  double wall_time;
  std::size_t isolated = 0;  // fluid particles with no fluid neighbour within 2h (count_isolated)
  bool has_crown = false;    // scenes with a film: the crown metrics below are measured
  CrownMetrics crown;
};

// diagnostics.csv's header and one row (docs/running.md lists the columns with their units:
// compare/ reads them by name).
std::string diagnostics_csv_header();
std::string diagnostics_csv_row(const DiagnosticsRow& r);

// gx, gy: the body force [m/s^2] (the potential energy is -m g.r; on a periodic axis the
// positions are unwrapped, so the work a body force along it did).
DiagnosticsRow diagnose(const Layout& layout, const double* y, double rho0, double gx, double gy);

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
