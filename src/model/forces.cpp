// Continuity (4), momentum (8), XSPH (9) and particle shifting's sums: the one loop over the
// fluid's pairs. It is compiled once per combination of the pair bits that the enabled terms
// declare (term.hpp), so a term that is off costs nothing inside the loop. The pair terms keep
// their few lines here, fused, rather than a pair loop each, which would read every pair's
// positions and kernel values again.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "crownsph/model/passes.hpp"

namespace crownsph {

void pressure_factors(ParticleArrays& P) {
  const std::size_t n = P.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    P.inv_rho2[i] = 1.0 / (P.rho[i] * P.rho[i]);
    P.p_rho2[i] = P.p[i] * P.inv_rho2[i];
  }
}

namespace {

// Particle shifting's share of pair (i, j) (shifting.cpp, term.hpp's kShiftSums): with
// V_j grad_i W_ij = V_j F r_ij. The self pair adds nothing (r_ii = 0).
inline void shift_pair(const ParticleArrays& P, const PairCoefficients& c, double xij, double yij,
                       double uij, double vij, double ri, std::uint32_t j, double w, double f,
                       double* sh) {
  const double vf = P.vol[j] * f, gx = vf * xij, gy = vf * yij;
  sh[0] -= xij * gx;  // r_ji (x) V_j grad_i W_ij
  sh[1] -= xij * gy;
  sh[2] -= yij * gy;
  const double k = w * c.shift_inv_w_d0, k2 = k * k, t = 1.0 + c.shift_r * k2 * k2;
  sh[3] += t * gx;
  sh[4] += t * gy;
  sh[5] -= uij * gx;  // (u_j - u_i) = -u_ij
  sh[6] -= uij * gy;
  sh[7] -= vij * gx;
  sh[8] -= vij * gy;
  const double dr = P.kind[j] == Kind::Fluid ? P.rho[j] - ri : 0.0;
  sh[9] += dr * gx;
  sh[10] += dr * gy;
}

template <unsigned Mask>
ForceInfo force_kernel(const ParticleArrays& P, const PairSource& pairs, const ModelParams& mp,
                       const PairCoefficients& c, double* ydot) {
  const std::size_t nf = P.nf;
  double* dx = ydot;
  double* dy = ydot + nf;
  double* du = ydot + 2 * nf;
  double* dv = ydot + 3 * nf;
  double* drho = ydot + 4 * nf;
  const double h = mp.h, eta2 = 0.01 * h * h, gy = mp.gravity_on ? mp.gravity : 0.0;
  const double gx = mp.gravity_on ? mp.gravity_x : 0.0;
  const double beta2 = 2.0 * c.beta, alpha2c = 2.0 * c.alpha * mp.c;  // Pi_ij (6)
  double max_phi = 0.0, max_acc2 = 0.0;  // |a|^2: a square root per pass, not per particle
  std::size_t n_pairs = 0;
#pragma omp parallel
  {
    const int thread = omp_get_thread_num();
#pragma omp for schedule(static) reduction(max : max_phi, max_acc2) reduction(+ : n_pairs)
    for (std::size_t i = 0; i < nf; ++i) {
      const double xi = P.x[i], yi = P.y[i], ui = P.u[i], vi = P.v[i], ri = P.rho[i];
      const double inv_ri2 = P.inv_rho2[i];
      const double pi = P.p_rho2[i];
      double sxxi = 0, sxyi = 0, syyi = 0;
      if constexpr ((Mask & kPairStress) != 0)
        sxxi = P.sxx[i] * inv_ri2, sxyi = P.sxy[i] * inv_ri2, syyi = P.syy[i] * inv_ri2;
      double ax = 0, ay = 0, cont = 0, xu = 0, xv = 0;
      double sh[kShiftSums] = {};  // shifting's sums (term.hpp), only with kPairShift
      const PairSource::Span nb = pairs.get(i, thread);
      n_pairs += nb.n;
      for (std::uint32_t q = 0; q < nb.n; ++q) {
        // grad_i W_ij = F r_ij: F is factored out of every sum (fewer operations per pair).
        const std::uint32_t j = nb.j[q];
        const double xij = xi - P.x[j], yij = yi - P.y[j], fq = nb.f[q], rj = P.rho[j];
        const double uij = ui - P.u[j], vij = vi - P.v[j], ur = uij * xij + vij * yij;
        cont += P.vol[j] * fq * ur;  // (4)
        const double inv_rj2 = P.inv_rho2[j];
        double iso = 0.0;  // coefficient of I in (8)
        if constexpr ((Mask & kPairPressure) != 0) iso -= pi + P.p_rho2[j];
        // phi and Pi_ij (6) of approaching pairs, without a branch (in a flow half the pairs
        // approach, a coin toss for the branch predictor) and with one division: with
        // d2 = r^2 + eta^2, hu = h min(u.r, 0) and inv = 1 / (d2^2 (rho_i + rho_j)),
        // phi = -hu / d2 = -hu inv d2 (rho_i + rho_j) and Pi_ij = 2 hu inv (beta hu - alpha c d2).
        const double hu = h * std::min(ur, 0.0);
        const double d2 = xij * xij + yij * yij + eta2;
        if constexpr ((Mask & kPairPi) != 0) {
          const double d2rs = d2 * (ri + rj), hu_inv = hu / (d2 * d2rs);
          max_phi = std::max(max_phi, -hu_inv * d2rs);
          iso -= hu_inv * (beta2 * hu - alpha2c * d2);
        } else {
          max_phi = std::max(max_phi, -hu / d2);
        }
        double fx = iso * xij, fy = iso * yij;
        if constexpr ((Mask & kPairStress) != 0) {  // (S_i / rho_i^2 + S_j / rho_j^2) . r_ij
          const double sxx = sxxi + P.sxx[j] * inv_rj2, sxy = sxyi + P.sxy[j] * inv_rj2,
                       syy = syyi + P.syy[j] * inv_rj2;
          fx += sxx * xij + sxy * yij;
          fy += sxy * xij + syy * yij;
        }
        const double mf = P.m[j] * fq;
        ax += mf * fx;
        ay += mf * fy;
        if constexpr ((Mask & kPairXsph) != 0) {
          const double k = P.m[j] * nb.w[q] / (0.5 * (ri + rj));  // (9)
          xu += k * uij;
          xv += k * vij;
        }
        if constexpr ((Mask & kPairShift) != 0)
          shift_pair(P, c, xij, yij, uij, vij, ri, j, nb.w[q], fq, sh);
      }
      if constexpr ((Mask & kPairShift) != 0)
        std::copy(sh, sh + kShiftSums, c.shift_sums->data() + kShiftSums * i);
      ax += gx;
      ay += gy;
      du[i] = ax;
      dv[i] = ay;
      drho[i] = ri * cont;
      dx[i] = ui - c.xsph_epsilon * xu;
      dy[i] = vi - c.xsph_epsilon * xv;
      max_acc2 = std::max(max_acc2, ax * ax + ay * ay);
    }
  }
  return {max_phi, std::sqrt(max_acc2), n_pairs};
}

using Kernel = ForceInfo (*)(const ParticleArrays&, const PairSource&, const ModelParams&,
                             const PairCoefficients&, double*);

template <unsigned... M>
constexpr std::array<Kernel, sizeof...(M)> make_table(std::integer_sequence<unsigned, M...>) {
  return {&force_kernel<M>...};
}

constexpr auto kKernels = make_table(std::make_integer_sequence<unsigned, 32>{});

}  // namespace

ForceInfo force_pass(const ParticleArrays& P, const PairSource& pairs, const ModelParams& mp,
                     unsigned bits, const PairCoefficients& c, double* ydot) {
  if (mp.pressure) bits |= kPairPressure;
  if ((bits & kPairShift) != 0) c.shift_sums->resize(kShiftSums * P.nf);
  return kKernels[bits & 31u](P, pairs, mp, c, ydot);
}

}  // namespace crownsph
