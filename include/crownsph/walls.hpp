#pragma once
// Wall particle values, recomputed at every evaluation (MODEL.md section 3):
// R-particles: Shepard interpolation (11) of the fluid pressure, zero velocity (no slip).
// I-particles: Shepard values at their fluid probe, extrapolated linearly through the wall.
#include "crownsph/neighbours.hpp"
#include "crownsph/particles.hpp"

namespace crownsph {

void update_walls(ParticleArrays& P, const WallSet& walls, const NeighbourList& nl,
                  const CellList& cells, const CubicSpline& kernel, const ModelParams& mp);

}  // namespace crownsph
