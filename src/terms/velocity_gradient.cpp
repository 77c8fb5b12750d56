// Physical viscosity: velocity gradient, deviatoric strain rate, tau = 2 mu eps (MODEL.md s. 2);
// or Morris 1997's Laplacian form.
#include "crownsph/terms.hpp"

namespace crownsph {

void viscous_stress_pass(ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp) {
  const std::size_t n = P.targets();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    double gxx = 0, gxy = 0, gyx = 0, gyy = 0;  // g_ab = d u^a / d x^b
    const double ui = P.u[i], vi = P.v[i], xi = P.x[i], yi = P.y[i];
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      const double du = P.vol[j] * (P.u[j] - ui), dv = P.vol[j] * (P.v[j] - vi);
      const double gx = nl.f[q] * (xi - P.x[j]), gy = nl.f[q] * (yi - P.y[j]);
      gxx += du * gx;
      gxy += du * gy;
      gyx += dv * gx;
      gyy += dv * gy;
    }
    const double div = mp.deviatoric * (gxx + gyy);
    const double two_mu = 2.0 * mp.mu;
    P.txx[i] = two_mu * (gxx - div);
    P.tyy[i] = two_mu * (gyy - div);
    P.txy[i] = two_mu * 0.5 * (gxy + gyx);
  }
}

void viscous_laplacian_pass(const ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp,
                            double* ydot) {
  const std::size_t nf = P.nf;
  const double eta2 = 0.01 * mp.h * mp.h, two_mu = 2.0 * mp.mu;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    const double xi = P.x[i], yi = P.y[i], ui = P.u[i], vi = P.v[i], ri = P.rho[i];
    double ax = 0, ay = 0;
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      const double dx = xi - P.x[j], dy = yi - P.y[j], r2 = dx * dx + dy * dy;
      // r_ij . grad_i W_ij = F r^2 (the self pair has r = 0 and adds nothing)
      const double k = P.m[j] * nl.f[q] * r2 / (P.rho[j] * (r2 + eta2));
      ax += k * (ui - P.u[j]);
      ay += k * (vi - P.v[j]);
    }
    ydot[2 * nf + i] += two_mu / ri * ax;
    ydot[3 * nf + i] += two_mu / ri * ay;
  }
}

}  // namespace crownsph
