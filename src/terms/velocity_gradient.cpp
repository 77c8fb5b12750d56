// Physical viscosity: velocity gradient, deviatoric strain rate, tau = 2 mu eps (MODEL.md s. 2).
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

}  // namespace crownsph
