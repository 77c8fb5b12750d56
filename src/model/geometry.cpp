// The model's hoop terms of the axisymmetric geometry (geometry.hpp).
#include "crownsph/model/geometry.hpp"

namespace crownsph {

void add_hoop_terms(const ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp,
                    bool stress, double* ydot) {
  const std::size_t nf = P.nf;
  const double d0 = mp.d0;
  double* du = ydot + 2 * nf;
  double* dv = ydot + 3 * nf;
  double* drho = ydot + 4 * nf;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    const double ri = hoop_radius(P.x[i], d0), xi = P.x[i], yi = P.y[i];
    double s = 0;  // sum_j V_j (r_i - r_j) u_j . grad_i W_ij, grad_i W_ij = F r_ij
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      const double dx = xi - P.x[j], dy = yi - P.y[j];
      s += P.vol[j] * nl.f[q] * (ri - signed_radius(P.x[j], d0)) * (P.u[j] * dx + P.v[j] * dy);
    }
    drho[i] += P.rho[i] * s / ri;
    if (!stress) continue;
    const double k = 1.0 / (ri * P.rho[i]);
    du[i] += k * (P.sxx[i] - P.stt[i]);
    dv[i] += k * P.sxy[i];
  }
}

}  // namespace crownsph
