// Surface tension (7), Morris 2000: smoothed colour, normals, surface stress.
#include <algorithm>
#include <cmath>

#include "crownsph/terms.hpp"

namespace crownsph {

void colour_pass(ParticleArrays& P, const NeighbourList& nl) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < P.nf; ++i) {
    double a = 0;
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) a += P.vol[nl.j[q]] * nl.w[q];
    P.colour[i] = a;
  }
  for (std::size_t i = P.nf; i < P.nf + P.nw; ++i) P.colour[i] = 1.0;
}

double flat_surface_band_integral(double h_over_d0, double normal_threshold) {
  // Lattice d0 = 1, rows y = 0, -1, -2, ... (top row y = 0), columns |x| <= 12: deep and wide
  // enough that the central column sees a full support below the band. Same sums as the passes.
  const CubicSpline k(h_over_d0);
  const int w = 12, depth = static_cast<int>(4 * h_over_d0) + 8;
  auto colour = [&](double x, double y) {
    double a = 0;
    for (int j = 0; j >= -depth; --j)
      for (int i = -w; i <= w; ++i) a += k.w(std::hypot(x - i, y - j));
    return a;
  };
  const double zeta = normal_threshold / h_over_d0;  // in units of 1/d0
  double integral = 0;
  for (int j = 0; j >= -depth + static_cast<int>(2 * h_over_d0) + 2; --j) {
    const double ai = colour(0, j);
    double ny = 0;
    for (int jj = 0; jj >= -depth; --jj)
      for (int i = -w; i <= w; ++i) {
        const double r = std::hypot(0.0 - i, j - jj);
        ny += (colour(i, jj) - ai) * k.f(r) * (j - jj);
      }
    if (std::abs(ny) > zeta) integral += std::abs(ny);  // times d0 = 1
  }
  return integral;
}

void surface_stress_pass(ParticleArrays& P, const NeighbourList& nl, const ModelParams& mp) {
  const double zeta = mp.normal_threshold / mp.h;  // |n| threshold (MODEL.md section 2: 0.01/h)
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < P.nf; ++i) {
    double nx = 0, ny = 0;
    const double ai = P.colour[i], xi = P.x[i], yi = P.y[i];
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      const double s = P.vol[j] * (P.colour[j] - ai);
      nx += s * (nl.f[q] * (xi - P.x[j]));
      ny += s * (nl.f[q] * (yi - P.y[j]));
    }
    const double n = std::hypot(nx, ny);
    if (mp.surface_csf) {
      const bool ok = n > zeta;
      P.nx[i] = ok ? nx / n : 0.0;
      P.ny[i] = ok ? ny / n : 0.0;
      P.nmag[i] = ok ? mp.surface_scale * n : 0.0;
      continue;
    }
    if (n > zeta) {
      const double ex = nx / n, ey = ny / n,
                   k = mp.sigma * mp.surface_scale * n;  // phi = sigma |n| (I - n^ n^)
      P.sxx[i] = k * (1.0 - ex * ex);
      P.sxy[i] = -k * ex * ey;
      P.syy[i] = k * (1.0 - ey * ey);
    } else {
      P.sxx[i] = P.sxy[i] = P.syy[i] = 0.0;
    }
  }
  for (std::size_t i = P.nf; i < P.nf + P.nw; ++i)
    P.sxx[i] = P.sxy[i] = P.syy[i] = P.nx[i] = P.ny[i] = P.nmag[i] = 0.0;
}

void curvature_pass(ParticleArrays& P, const NeighbourList& nl) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < P.nf; ++i) {
    if (P.nmag[i] == 0.0) {
      P.kappa[i] = 0.0;
      continue;
    }
    double div = 0, norm = 0;
    const double xi = P.x[i], yi = P.y[i];
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      if (P.nmag[j] == 0.0) continue;
      const double gx = nl.f[q] * (xi - P.x[j]), gy = nl.f[q] * (yi - P.y[j]);
      div += P.vol[j] * ((P.nx[j] - P.nx[i]) * gx + (P.ny[j] - P.ny[i]) * gy);
      norm += P.vol[j] * nl.w[q];
    }
    P.kappa[i] = norm > 0 ? -div / norm : 0.0;
  }
}

void smooth_curvature(ParticleArrays& P, const NeighbourList& nl) {
  const std::size_t n = P.size();
  std::copy(P.kappa.begin(), P.kappa.begin() + static_cast<std::ptrdiff_t>(n),
            P.kappa_prev.begin());
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < P.nf; ++i) {
    if (P.nmag[i] == 0.0) continue;
    double sk = 0, sw = 0;
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      if (P.nmag[j] == 0.0) continue;  // walls have none
      const double vw = P.vol[j] * nl.w[q];
      sk += vw * P.kappa_prev[j];
      sw += vw;
    }
    P.kappa[i] = sk / sw;  // sw > 0: i itself has a normal
  }
}

}  // namespace crownsph
