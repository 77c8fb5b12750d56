#pragma once
// One function per physical term or pass of MODEL.md section 2. Each reads the particle arrays
// and the neighbour lists; none knows about integrators.
#include "crownsph/neighbours.hpp"
#include "crownsph/particles.hpp"

namespace crownsph {

// Smoothed colour a^_i = sum_j V_j W_ij for fluid particles; walls keep a = 1 (they are
// never a free surface). Surface tension only.
void colour_pass(ParticleArrays& P, const NeighbourList& nl);

// Normals n_i = sum_j V_j (a^_j - a^_i) grad W_ij and surface stress phi_i (7).
void surface_stress_pass(ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp);

// Velocity gradient, strain rate with the deviatoric factor, tau = 2 mu eps, for fluid and wall
// particles. Physical viscosity only.
void viscous_stress_pass(ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp);

// Of one evaluation: what the step-size bounds need.
struct ForceInfo {
  double max_phi = 0.0;    // max over approaching pairs of |phi_ij| (6) [m/s]
  double max_accel = 0.0;  // max |du/dt| [m/s^2]
};

// Continuity (4), momentum (8) with the enabled terms, and XSPH (9): writes dy/dt of the
// fluid particles in the state layout (x, y, u, v, rho blocks of nf).
ForceInfo force_pass(const ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp, double* ydot);

struct MlsStats {
  std::size_t shepard_fallbacks = 0;
};

// First-order MLS density (10) for the fluid particles, Shepard where the 3x3 moment matrix
// is ill-conditioned. Writes nf densities.
MlsStats mls_density(const ParticleArrays& P, const NeighbourList& nl, const CubicSpline& kernel, double* rho_out);

}  // namespace crownsph
