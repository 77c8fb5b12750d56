#pragma once
// Everything one evaluation of f(t, y) sees, structure of arrays: fluid particles [0, nf),
// wall particles [nf, nf + nw), mirror images across the symmetry plane [nf + nw, n).
#include <cstdint>
#include <vector>

#include "crownsph/layout.hpp"

namespace crownsph {

struct ParticleArrays {
  std::size_t nf = 0, nw = 0, ng = 0;
  std::vector<double> x, y, u, v, rho, p, m, vol;  // vol = m / rho
  std::vector<Kind> kind;
  std::vector<std::uint32_t> ghost_source;  // ng entries: the particle each ghost mirrors
  std::vector<double> colour;               // smoothed colour a^ (surface tension)
  std::vector<double> sxx, sxy, syy;        // surface stress phi (7)
  std::vector<double> nx, ny, nmag, kappa;  // unit normal, scaled |n|, curvature (csf form)
  std::vector<double> kappa_prev;           // curvature before a smoothing pass (csf form)
  std::vector<double> txx, txy, tyy;        // viscous stress tau = 2 mu eps
  std::vector<double> inv_rho2, p_rho2;     // 1 / rho^2 and p / rho^2, per particle for (8)
  std::size_t size() const { return nf + nw + ng; }
  std::size_t targets() const { return nf + nw; }  // particles that own a neighbour list
};

// The physical constants and switches the terms need (from the Scene).
struct ModelParams {
  double rho0, c, mu, sigma, gravity;
  double alpha_pi, beta_pi, xsph_epsilon, deviatoric;
  double h, d0;
  double surface_scale;     // multiplies |n| in the surface stress: 1, or 1/(band integral)
  double normal_threshold;  // zeta h: a particle has a normal where |n| > zeta [-]
  int curvature_smoothing;  // Shepard passes over the curvature (csf form)
  bool pressure, viscosity, artificial_viscosity, surface_tension, gravity_on, xsph, mls;
  bool surface_csf;   // curvature form instead of the stress form (7)
  bool wall_tension;  // wall particles may take negative pressure (MODEL.md: yes)
  double p_of_rho(double rho) const { return c * c * (rho - rho0); }  // (1)
  double rho_of_p(double p) const { return rho0 + p / (c * c); }      // inverse of (1)
};

// Mirror images across x = 0: x and the x-components of vectors change sign, and so do the
// off-diagonal components of tensors; scalars are copied.
void mirror_state(ParticleArrays& P);
void mirror_colour(ParticleArrays& P);
void mirror_surface_stress(ParticleArrays& P);
void mirror_normals(ParticleArrays& P);
void mirror_curvature(ParticleArrays& P);
void mirror_viscous_stress(ParticleArrays& P);

}  // namespace crownsph
