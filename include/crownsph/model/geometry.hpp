#pragma once
// The axisymmetric geometry (domain.geometry = "axisymmetric", docs/model.md): x is the radius r,
// y the axis z, and each particle a ring about the axis. The SPH sums of (4) and (8) stay those of
// the meridional plane (r, z): each fluid particle's planar mass is m_i = mu_i / r_i, mu_i its
// ring's mass per radian (fixed), so that V_i = m_i / rho_i is its cross-section's area and the
// sums are the plane's gradients and divergences. What the plane lacks of the cylindrical
// operators is added after the loop (add_hoop_terms), and each term adds its own part.
#include <algorithm>
#include <cmath>

#include "crownsph/model/particles.hpp"
#include "crownsph/neighbours/neighbours.hpp"

namespace crownsph {

// The radius by which a particle's hoop terms divide: |x|, kept at least d0/4 so that nothing
// divides by 0 at the axis (the lattice's first column sits at d0/2, and the axis's mirror images
// push a particle back before it nears r = 0).
inline double hoop_radius(double x, double d0) {
  return std::max(std::abs(x), 0.25 * d0);
}
// The same with the sign of x, for the axis's mirror images (x < 0), where a field odd in r over
// r is the source's.
inline double signed_radius(double x, double d0) {
  return x < 0 ? -hoop_radius(x, d0) : hoop_radius(x, d0);
}

// The model's hoop terms, added to f's rates for the fluid after the pair loop.
// - Continuity (4) with the cylinder's divergence (1/r) div(r u): rho_i sum_j V_j (u_i - (r_j /
//   r_i) u_j) . grad_i W_ij, the loop's plane part plus (rho_i / r_i) sum_j V_j (r_i - r_j)
//   u_j . grad_i W_ij here (r_j signed: the mirror image's r u_r is its source's). Paired so with
//   the plane's pressure force, the energy sum_i 2 pi r_i m_i (u_i^2 / 2 + e(rho_i)) has no
//   source; the plain -rho u_r / r left one, and a wave focused on the axis broke the
//   cylindrical tank at 0.25 s.
// - The divergence of the terms' stress S beyond the plane's, ((S_rr - S_theta,theta) / r, S_rz /
//   r) / rho (with `stress`: whether a term adds to S). The pressure has none: grad p is (dp/dr,
//   dp/dz).
void add_hoop_terms(const ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp,
                    bool stress, double* ydot);

}  // namespace crownsph
