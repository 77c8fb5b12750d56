// Density re-initialisation (10), Colagrossi & Landrini 2003, first-order MLS.
#include <Eigen/Dense>
#include <cmath>

#include "crownsph/model/passes.hpp"

namespace crownsph {

namespace {
// Below this reciprocal condition number (of the moment matrix in coordinates scaled by h)
// the linear correction is not trusted and the Shepard form is used. A full interior support
// gives about 0.1-0.3; a particle with a one-sided half support still gives ~1e-2.
constexpr double kMinRcond = 1e-3;
}  // namespace

MlsStats mls_density(const ParticleArrays& P, const NeighbourList& nl, const Kernel& kernel,
                     double* rho_out) {
  const double inv_h = 1.0 / kernel.h();
  std::size_t fallbacks = 0;
#pragma omp parallel for schedule(static) reduction(+ : fallbacks)
  for (std::size_t i = 0; i < P.nf; ++i) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    double mw = 0, vw = 0;
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      const Eigen::Vector3d b(1.0, (P.x[i] - P.x[j]) * inv_h, (P.y[i] - P.y[j]) * inv_h);
      A.noalias() += (P.vol[j] * nl.w[q]) * (b * b.transpose());
      mw += P.m[j] * nl.w[q];
      vw += P.vol[j] * nl.w[q];
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(A, Eigen::EigenvaluesOnly);
    const auto& lam = eig.eigenvalues();  // ascending
    if (!(lam(0) > kMinRcond * lam(2))) {
      rho_out[i] = mw / vw;  // Shepard fallback
      ++fallbacks;
      continue;
    }
    const Eigen::Vector3d beta = A.ldlt().solve(Eigen::Vector3d::UnitX());
    double rho = 0;
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      const double wm =
          beta(0) + beta(1) * (P.x[i] - P.x[j]) * inv_h + beta(2) * (P.y[i] - P.y[j]) * inv_h;
      rho += P.m[j] * wm * nl.w[q];
    }
    rho_out[i] = rho;
  }
  return {fallbacks};
}

}  // namespace crownsph
