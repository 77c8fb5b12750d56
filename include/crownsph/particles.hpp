#pragma once
// Everything one evaluation of f(t, y) sees, structure of arrays: fluid particles [0, nf),
// wall particles [nf, nf + nw), ghosts (mirror and periodic images, ghosts.hpp) [nf + nw, n).
#include <cstdint>
#include <vector>

#include "crownsph/layout.hpp"

namespace crownsph {

struct ParticleArrays {
  std::size_t nf = 0, nw = 0, ng = 0;
  std::vector<double> x, y, u, v, rho, p, m, vol;  // vol = m / rho
  std::vector<Kind> kind;
  std::vector<double> colour;                   // smoothed colour a^ (surface tension)
  std::vector<double> sxx, sxy, syy;            // surface stress phi (7)
  std::vector<double> nx, ny, nmag, kappa;      // unit normal, scaled |n|, curvature (csf form)
  std::vector<double> kappa_prev;               // curvature before a smoothing pass (csf form)
  std::vector<double> txx, txy, tyy;            // viscous stress tau = 2 mu eps
  std::vector<double> inv_rho2, p_rho2;         // 1 / rho^2 and p / rho^2, per particle for (8)
  std::vector<double> drho_x, drho_y, drho_ok;  // renormalised grad rho, and 1 where it exists
  std::size_t size() const { return nf + nw + ng; }
  std::size_t targets() const { return nf + nw; }  // particles that own a neighbour list
  // Room for n particles in every array (new entries zero, Kind::Fluid).
  void resize(std::size_t n) {
    for (auto* a :
         {&x,     &y,        &u,      &v,          &rho,    &p,      &m,      &vol, &colour,
          &sxx,   &sxy,      &syy,    &txx,        &txy,    &tyy,    &nx,     &ny,  &nmag,
          &kappa, &inv_rho2, &p_rho2, &kappa_prev, &drho_x, &drho_y, &drho_ok})
      a->resize(n, 0.0);
    kind.resize(n, Kind::Fluid);
  }
};

enum class DensityDiffusion { None, Molteni, Antuono, Fourtakas };

// The physical constants and switches the terms need (from the Scene).
struct ModelParams {
  double rho0, c, mu, sigma, gravity, gravity_x;  // body force (gravity_x, gravity) [m/s^2]
  double alpha_pi, beta_pi, xsph_epsilon, deviatoric;
  double h, d0;
  double surface_scale;     // multiplies |n| in the surface stress: 1, or 1/(band integral)
  double normal_threshold;  // zeta h: a particle has a normal where |n| > zeta [-]
  int curvature_smoothing;  // Shepard passes over the curvature (csf form)
  bool pressure, viscosity, artificial_viscosity, surface_tension, gravity_on, xsph, mls;
  bool surface_csf;        // curvature form instead of the stress form (7)
  bool viscous_laplacian;  // Morris 1997's Laplacian instead of the stress form (9)
  bool wall_tension;       // wall particles may take negative pressure (MODEL.md: yes)
  DensityDiffusion density_diffusion = DensityDiffusion::None;  // delta-SPH, issue 17
  double delta = 0.1;
  double p_of_rho(double rho) const { return c * c * (rho - rho0); }  // (1)
  double rho_of_p(double p) const { return rho0 + p / (c * c); }      // inverse of (1)
};

}  // namespace crownsph
