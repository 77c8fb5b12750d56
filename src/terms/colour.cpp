// Surface tension (7), Morris 2000: smoothed colour, normals, surface stress.
#include <cmath>

#include "crownsph/terms.hpp"

namespace crownsph {

void colour_pass(ParticleArrays& P, const NeighbourList& nl) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < P.nf; ++i) {
    double a = 0;
    for (std::uint32_t q = nl.offset[i]; q < nl.offset[i + 1]; ++q) a += P.vol[nl.j[q]] * nl.w[q];
    P.colour[i] = a;
  }
  for (std::size_t i = P.nf; i < P.nf + P.nw; ++i) P.colour[i] = 1.0;
}

void surface_stress_pass(ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp) {
  const double zeta = 0.01 / mp.h;  // |n| threshold of MODEL.md section 2
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < P.nf; ++i) {
    double nx = 0, ny = 0;
    const double ai = P.colour[i];
    for (std::uint32_t q = nl.offset[i]; q < nl.offset[i + 1]; ++q) {
      const std::uint32_t j = nl.j[q];
      const double s = P.vol[j] * (P.colour[j] - ai);
      nx += s * nl.gx[q];
      ny += s * nl.gy[q];
    }
    const double n = std::hypot(nx, ny);
    if (n > zeta) {
      const double ex = nx / n, ey = ny / n, k = mp.sigma * n;  // phi = sigma |n| (I - n^ n^)
      P.sxx[i] = k * (1.0 - ex * ex);
      P.sxy[i] = -k * ex * ey;
      P.syy[i] = k * (1.0 - ey * ey);
    } else {
      P.sxx[i] = P.sxy[i] = P.syy[i] = 0.0;
    }
  }
  for (std::size_t i = P.nf; i < P.nf + P.nw; ++i) P.sxx[i] = P.sxy[i] = P.syy[i] = 0.0;
}

}  // namespace crownsph
