#pragma once
// The passes of the model itself (MODEL.md section 2) that every scene runs: the pair loop of
// continuity (4), momentum (8) and XSPH (9), and the MLS density (10). The optional physical
// terms are units of their own (term.hpp, src/terms/). None knows about integrators.
#include "crownsph/model/particles.hpp"
#include "crownsph/neighbours/neighbours.hpp"
#include "crownsph/terms/term.hpp"

namespace crownsph {

// Of one evaluation: what the step-size bounds need.
struct ForceInfo {
  double max_phi = 0.0;    // max over approaching pairs of |phi_ij| (6) [m/s]
  double max_accel = 0.0;  // max |du/dt| [m/s^2]
  std::size_t pairs = 0;   // fluid-particle neighbour pairs summed over, self included
};

// 1/rho^2 and p/rho^2 of every particle, once, instead of a division per pair in (8).
void pressure_factors(ParticleArrays& P);

// Continuity (4), momentum (8) with the pair terms in `bits` (PairBits), gravity, and XSPH (9):
// writes dy/dt of the fluid particles in the state layout (x, y, u, v, rho blocks of nf).
// Needs pressure_factors.
ForceInfo force_pass(const ParticleArrays& P, const PairSource& pairs, const ModelParams& mp,
                     unsigned bits, const PairCoefficients& c, double* ydot);

struct MlsStats {
  std::size_t shepard_fallbacks = 0;
};

// First-order MLS density (10) for the fluid particles, Shepard where the 3x3 moment matrix
// is ill-conditioned. Writes nf densities.
MlsStats mls_density(const ParticleArrays& P, const NeighbourList& nl, const Kernel& kernel,
                     double* rho_out);

}  // namespace crownsph
