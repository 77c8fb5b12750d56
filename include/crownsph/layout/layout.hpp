#pragma once
// Particles generated from a Scene (MODEL.md sections 3 and 5): fluid on the square lattice,
// wall R-particles on each wall line and I-particles behind it out to the kernel support.
#include <cstdint>
#include <vector>

#include "crownsph/box.hpp"
#include "crownsph/layout/ghost_spec.hpp"
#include "crownsph/scene/scene.hpp"

namespace crownsph {

enum class Kind : std::uint8_t { Fluid = 0, WallR = 1, WallI = 2 };

// Initial fluid state, structure of arrays. Mass per particle m = rho0 d0^2 (per unit depth).
struct FluidSet {
  std::vector<double> x, y, u, v, rho;
  double mass = 0.0;  // [kg/m]
  std::size_t size() const { return x.size(); }
};

// Fixed wall particles. For an I-particle: its foot (the R-particle it extrapolates through),
// its fluid probe point at distance d0 inside the fluid along the wall normal, and d_I/d_F.
struct WallSet {
  std::vector<double> x, y;
  std::vector<Kind> kind;
  std::vector<int> foot;  // R index (into this set) for I-particles, own index for R
  std::vector<double> probe_x, probe_y, ratio;  // ratio = d_I/d_F
  // The wall's velocity [m/s]: at R-particles the wall's; at I-particles the part of their
  // foot's along their own wall line, the velocity they extrapolate through.
  std::vector<double> u, v;
  double mass = 0.0;
  std::size_t size() const { return x.size(); }
};

// The wall lines after snapping to the lattice (absent walls are +-infinity).
struct WallLines {
  double left, right, bottom, top;
};

struct Layout {
  FluidSet fluid;
  WallSet walls;
  WallLines lines;
  Box domain;      // leaving it stops the run
  Box search_box;  // the cell list's box: domain plus wall rows and one support
  bool symmetry_plane = false;
  bool axisymmetric = false;  // x is the radius; fluid particle i is a ring of mass 2 pi x_i m (x_i
                              // its initial radius, fluid.x), whatever its radius now
  GhostSpec ghosts;           // symmetry plane and periodic axes
  double d0 = 0.0, h = 0.0;
  int wall_rows = 0;  // I-rows behind each wall: ceil(2h/d0)
  // A process's share of a run (parallel/decomposition.hpp): the global numbers of its fluid
  // particles and walls, and the whole run's particle count; empty and 0 for a whole run.
  std::vector<std::size_t> global_fluid, global_walls;
  std::size_t global_particles = 0;
};

Layout make_layout(const Scene& scene);

}  // namespace crownsph
