#pragma once
// One function per physical term or pass of MODEL.md section 2. Each reads the particle arrays
// and the neighbour lists; none knows about integrators.
#include "crownsph/neighbours.hpp"
#include "crownsph/particles.hpp"

namespace crownsph {

// Smoothed colour a^_i = sum_j V_j W_ij for fluid particles; walls keep a = 1 (they are
// never a free surface). Surface tension only.
void colour_pass(ParticleArrays& P, const NeighbourList& nl);

// The integral of |n| across a flat free surface of the square lattice (in units where the
// colour jumps by 1), over the rows where |n| exceeds the threshold zeta = normal_threshold / h:
// the fraction of the unit jump that the smoothed colour of a free surface captures. About 0.23
// at h/d0 = 1.5 (a two-phase interface would give 1).
double flat_surface_band_integral(double h_over_d0, double normal_threshold);

// Normals n_i = sum_j V_j (a^_j - a^_i) grad W_ij and surface stress phi_i (7).
// With the csf form it stores the unit normal and |n| instead of phi.
void surface_stress_pass(ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp);

// csf form: kappa_i = -sum_j V_j (n^_j - n^_i).grad W_ij / sum_j V_j W_ij over the particles j
// that have a normal (Morris 2000's correction for the truncated support near the surface).
void curvature_pass(ParticleArrays& P, const NeighbourList& nl);

// csf form: one pass of kappa_i <- sum_j V_j W_ij kappa_j / sum_j V_j W_ij over the particles j
// (self included) that have a normal; needs the images' curvature (mirror_curvature).
void smooth_curvature(ParticleArrays& P, const NeighbourList& nl);

// Velocity gradient, strain rate with the deviatoric factor, tau = 2 mu eps, for fluid and wall
// particles. Physical viscosity only.
void viscous_stress_pass(ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp);

// Morris, Fox & Zhu 1997's viscous term, the alternative to the stress form: adds
//   du_i/dt += sum_j m_j 2 mu (r_ij . grad_i W_ij) / (rho_i rho_j (r_ij^2 + eta^2)) u_ij
// (eta^2 = 0.01 h^2) to the fluid's accelerations in ydot. One pair sum of first differences,
// so it sees the odd-even velocity mode that the stress form's two first derivatives miss.
void viscous_laplacian_pass(const ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp,
                            double* ydot);

// delta-SPH (density_diffusion.cpp): the renormalised density gradient of every fluid particle
// (antuono's form needs it), and how many fell back to no gradient (an ill-conditioned
// renormalisation matrix: free surface, filament).
std::size_t density_gradient_pass(ParticleArrays& P, const NeighbourList& nl);
// Adds the density diffusion term of mp.density_diffusion to drho/dt in ydot.
void density_diffusion_pass(const ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp,
                            double* ydot);

// Of one evaluation: what the step-size bounds need.
struct ForceInfo {
  double max_phi = 0.0;    // max over approaching pairs of |phi_ij| (6) [m/s]
  double max_accel = 0.0;  // max |du/dt| [m/s^2]
  std::size_t pairs = 0;   // fluid-particle neighbour pairs summed over, self included
};

// 1/rho^2 and p/rho^2 of every particle, once, instead of a division per pair in (8).
void pressure_factors(ParticleArrays& P);

// Continuity (4), momentum (8) with the enabled terms, and XSPH (9): writes dy/dt of the
// fluid particles in the state layout (x, y, u, v, rho blocks of nf). Needs pressure_factors.
ForceInfo force_pass(const ParticleArrays& P, const PairSource& pairs, const ModelParams& mp,
                     double* ydot);

struct MlsStats {
  std::size_t shepard_fallbacks = 0;
};

// First-order MLS density (10) for the fluid particles, Shepard where the 3x3 moment matrix
// is ill-conditioned. Writes nf densities.
MlsStats mls_density(const ParticleArrays& P, const NeighbourList& nl, const CubicSpline& kernel,
                     double* rho_out);

}  // namespace crownsph
