// delta-SPH density diffusion (issue 17): a term D_i in the continuity equation (4) that moves
// each density towards its neighbours', continuous in the state (unlike the MLS
// re-initialisation (10), which jumps), so that the model stays an ODE.
//   D_i = 2 delta h c sum_j V_j psi_ij (r_ij . grad_i W_ij) / (r_ij^2 + eta^2),  eta^2 = 0.01 h^2
//   molteni (Molteni & Colagrossi 2009): psi_ij = rho_i - rho_j
//   fourtakas (Fourtakas et al. 2019): psi_ij = rho_i - rho_j - rho0 g.r_ij / c^2, less the
//     hydrostatic difference of (1), so that liquid at rest under gravity gets no diffusion
//   antuono (Antuono et al. 2010): psi_ij = rho_i - rho_j - (grad rho_i^L + grad rho_j^L).r_ij / 2
//     with the renormalised gradients of density_gradient_pass; molteni's psi where the
//     renormalisation matrix is ill-conditioned (free surface, filaments).
// The sum runs over fluid particles and fluid ghosts only (docs/model.md: wall densities come
// from the equation of state of an interpolated pressure, not from (4)).
#include <Eigen/Dense>
#include <cmath>

#include "crownsph/terms.hpp"

namespace crownsph {

std::size_t density_gradient_pass(ParticleArrays& P, const NeighbourList& nl) {
  std::size_t fallbacks = 0;
#pragma omp parallel for schedule(static) reduction(+ : fallbacks)
  for (std::size_t i = 0; i < P.nf; ++i) {
    Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    const double xi = P.x[i], yi = P.y[i], ri = P.rho[i];
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      if (P.kind[j] != Kind::Fluid) continue;
      const double xji = P.x[j] - xi, yji = P.y[j] - yi, f = nl.f[q], v = P.vol[j];
      const Eigen::Vector2d dw(-f * xji, -f * yji);  // grad_i W_ij = F r_ij = -F r_ji
      M += v * Eigen::Vector2d(xji, yji) * dw.transpose();
      g += (P.rho[j] - ri) * v * dw;
    }
    // A full support gives M = I; a free surface or a filament leaves it near singular.
    const double det = M.determinant();
    const bool ok = std::abs(det) > 0.25 && std::isfinite(det);
    const Eigen::Vector2d gl = ok ? Eigen::Vector2d(M.inverse() * g) : Eigen::Vector2d::Zero();
    P.drho_x[i] = gl.x();
    P.drho_y[i] = gl.y();
    P.drho_ok[i] = ok ? 1.0 : 0.0;
    fallbacks += ok ? 0 : 1;
  }
  return fallbacks;
}

void density_diffusion_pass(const ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp,
                            double* ydot) {
  const std::size_t nf = P.nf;
  const double h = mp.h, eta2 = 0.01 * h * h, k = 2.0 * mp.delta * h * mp.c;
  const bool g_on = mp.gravity_on && mp.density_diffusion == DensityDiffusion::Fourtakas;
  const double hx = g_on ? mp.rho0 * mp.gravity_x / (mp.c * mp.c) : 0.0;  // rho0 g / c^2
  const double hy = g_on ? mp.rho0 * mp.gravity / (mp.c * mp.c) : 0.0;
  const bool antuono = mp.density_diffusion == DensityDiffusion::Antuono;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    const double xi = P.x[i], yi = P.y[i], ri = P.rho[i];
    const bool ok_i = antuono && P.drho_ok[i] != 0.0;
    double d = 0;
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      if (P.kind[j] != Kind::Fluid) continue;
      const double xij = xi - P.x[j], yij = yi - P.y[j], r2 = xij * xij + yij * yij;
      double psi = ri - P.rho[j] - (hx * xij + hy * yij);
      if (ok_i && P.drho_ok[j] != 0.0)
        psi -= 0.5 * ((P.drho_x[i] + P.drho_x[j]) * xij + (P.drho_y[i] + P.drho_y[j]) * yij);
      d += P.vol[j] * psi * nl.f[q] * r2 / (r2 + eta2);  // r_ij . grad_i W_ij = F r^2
    }
    ydot[4 * nf + i] += k * d;
  }
}

}  // namespace crownsph
