// physics.surface_form = "pairwise" (docs/model.md, "The pair tension"): a central force between
// every two particles of the surface band whose normals face the same way, F_ij = sigma k
// (lambda_i + lambda_j)/2 w_ij r^_ij, plus repulsive cores below d0. Central and antisymmetric, it
// conserves linear and angular momentum, and it holds on sheets thinner than the kernel's support.
// - a_i = V_i delta_i / d0, each band particle's share of its surface, from the interface delta
//   with the colour's deficiency as its measure: the tension sits in the outer row.
// - lambda_i = a_i / tau_i renormalises i's pairs to carry sigma over a_i whatever the arrangement
//   of its neighbours (tau_i: the Kirkwood-Buff tension its pairs carry per unit weight); without
//   it a lattice disc held 1.3 sigma/R. Kept within [0.5, 1.5] times a flat face's.
// - k is set on a flat lattice face so that the pairs and the band's pressures together carry
//   sigma across a cut normal to it (a 4-row sheet: 1.007 x 2 sigma).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "crownsph/ghosts/ghosts.hpp"
#include "crownsph/terms/surface/pair_lambda.hpp"
#include "crownsph/terms/surface/surface.hpp"

namespace crownsph::surface {
namespace {

constexpr double kThreshold = 0.03;  // zeta h: at MODEL.md's 0.01 the bulk's noise gets shares
constexpr double kLambdaLow = 0.5, kLambdaHigh = 1.5;
// The cores, sigma eps (W_ij/W(r0))^4 - 1 where W_ij > W(r0): the band's, eps = (a_i a_j)^(2/3)
// (d0/h)^2, at least kBulkCore; the bulk's, eps = kBulkCore, from r0 = d0 between bulk particles
// and r0 = kBandBulk d0 between the band and the bulk. The spline's gradient vanishes at r = 0, so
// the pressure alone cannot part a pressed pair: without the cores pairs spread (the square drop at
// L/40: 784 of 1600 by 100 ms) and the band's second row, whose share is near 0, pairs up.
constexpr double kBulkCore = 0.25, kBandBulk = 0.95;
// The stiffest mode, 4.95 sqrt(sigma / (rho h^3)) on a disc at rest: times MODEL.md's bound at k =
// 0.25, |lambda| dt = 0.19, where pc keeps its growth over 10 ms under 1e4 (docs/integrators.md).
constexpr double kStep = 0.39;

double core_profile(double w_ratio) {  // (W_ij/W(r0))^4 - 1 where positive
  const double f2 = w_ratio * w_ratio, f4 = f2 * f2;
  return f4 > 1 ? f4 - 1 : 0.0;
}
// The attraction per unit lambda in units of sigma: bb t^4 q^3 (2 - q) (d0/h)^2, with bb = (a_i
// a_j)^(2/3), t^2 = 1 - (m^.r^)^2 the pair's tangentiality about its mean normal m^ and q = r/h:
// the profile grows up to q = 1.5, so that first and second neighbours hold each other apart.
double pair_attraction(double bb, double t2, double q, double d0_over_h) {
  return bb * t2 * t2 * q * q * q * (2 - q) * d0_over_h * d0_over_h;
}
// The pair's Kirkwood-Buff tension (tangential minus normal virial) per unit weight, in sigma d0.
double pair_virial(double r_over_d0, double t2) {
  return 0.5 * r_over_d0 * (2 * t2 - 1);
}

// The least-squares solution of A x = b by the normal equations and Gaussian elimination (a
// 10-unknown system, once; Eigen's dense solvers draw GCC 12's false AVX-512 warning).
std::vector<double> least_squares(const std::vector<std::vector<double>>& A,
                                  const std::vector<double>& b) {
  const std::size_t m = A.size(), n = A.front().size();
  std::vector<std::vector<double>> N(n, std::vector<double>(n + 1, 0.0));  // [A^T A | A^T b]
  for (std::size_t r = 0; r < m; ++r)
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) N[i][j] += A[r][i] * A[r][j];
      N[i][n] += A[r][i] * b[r];
    }
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(N[r][c]) > std::abs(N[pivot][c])) pivot = r;
    std::swap(N[c], N[pivot]);
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = N[r][c] / N[c][c];
      for (std::size_t j = c; j <= n; ++j) N[r][j] -= f * N[c][j];
    }
  }
  std::vector<double> x(n, 0.0);
  for (std::size_t c = n; c-- > 0;) {
    double s = N[c][n];
    for (std::size_t j = c + 1; j < n; ++j) s -= N[c][j] * x[j];
    x[c] = s / N[c][c];
  }
  return x;
}

// On the flat lattice face (d0 = sigma = 1, rows from the face down): the interface delta's C, k,
// and the face's mean lambda. The pairs pull the band's rows together across the face; the rows'
// pressures p_r that balance them are solved for (least squares over rows deeper than the
// unknowns, where their alternating tail has died out), and k makes pairs and pressures carry
// sigma across a cut between two columns. Calibrated on the Kirkwood-Buff tension alone a face
// carried 0.933 sigma: the discrete pressure of (8) transmits more along a free face than a
// continuum's would.
struct Calibration {
  double C;  // the interface delta's constant (interface_delta_constant)
  double k, lambda_flat;
};
Calibration calibrate(const Kernel& kernel) {
  const double h_over_d0 = kernel.h();
  const std::vector<double> a = interface_delta_rows(kernel, kThreshold, Measure::Deficiency);
  const double C = interface_delta_constant(a, kernel);
  const int band = static_cast<int>(a.size()), w = static_cast<int>(std::ceil(2 * h_over_d0));
  std::vector<double> tau(a.size(), 0.0), lambda(a.size(), 0.0);
  auto each_pair = [&](auto&& visit) {  // visit(ri, rj, c, r, attraction per unit lambda)
    for (int ri = 0; ri < band; ++ri)
      for (int rj = 0; rj < band; ++rj)
        for (int c = -w; c <= w; ++c) {
          const double r = std::hypot(c, ri - rj), q = r / h_over_d0;
          if (a[ri] == 0.0 || a[rj] == 0.0 || r == 0.0 || !(q < 2.0)) continue;
          visit(ri, rj, c, r,
                pair_attraction(std::cbrt(C * a[ri] * C * a[rj] * C * a[ri] * C * a[rj]),
                                c * c / (r * r), q, 1.0 / h_over_d0));
        }
  };
  each_pair([&](int ri, int, int c, double r, double wa) {
    tau[ri] += wa * pair_virial(r, c * c / (r * r));
  });
  double sa = 0, st = 0;
  for (int r = 0; r < band; ++r) {
    if (a[r] == 0.0) continue;
    lambda[r] = C * a[r] / tau[r];
    sa += C * a[r];
    st += tau[r];
  }
  const int rows = band + 6, unknown = band;
  auto each_lattice_pair = [&](auto&& visit) {  // every pair of the top rows within the support
    for (int ri = 0; ri < rows; ++ri)
      for (int rj = 0; rj < rows; ++rj)
        for (int c = -w; c <= w; ++c) {
          const double r = std::hypot(c, ri - rj);
          if (r != 0.0 && r < kernel.support()) visit(ri, rj, c, r);
        }
  };
  // The force of (8) on a row-r particle: -sum_j (p_r + p_s) F(r_ij) (y_i - y_j), V = d0^2.
  std::vector<std::vector<double>> A(rows, std::vector<double>(unknown, 0.0));
  std::vector<double> minus_pull(rows, 0.0);
  each_pair([&](int ri, int rj, int, double r, double wa) {
    minus_pull[ri] -= 0.5 * (lambda[ri] + lambda[rj]) * wa * (ri - rj) / r;
  });
  each_lattice_pair([&](int ri, int rj, int, double r) {
    const double g = -kernel.f(r) * (rj - ri);
    if (ri < unknown) A[ri][ri] += g;
    if (rj < unknown) A[ri][rj] += g;
  });
  const std::vector<double> p = least_squares(A, minus_pull);
  auto pressure = [&](int r) { return r < unknown ? p[r] : 0.0; };
  // Across the cut between columns 0 and 1 a pair c columns apart crosses it c times; each pair's
  // share goes half to each of its rows (summed by rows, as the depth of the tension once was).
  std::vector<double> share(static_cast<std::size_t>(rows), 0.0);
  auto add = [&](int ri, int rj, double t) {
    share[ri] += 0.5 * t;
    share[rj] += 0.5 * t;
  };
  each_pair([&](int ri, int rj, int c, double r, double wa) {
    if (c > 0) add(ri, rj, 0.5 * (lambda[ri] + lambda[rj]) * wa * c * c / r);
  });
  each_lattice_pair([&](int ri, int rj, int c, double r) {
    if (c > 0) add(ri, rj, (pressure(ri) + pressure(rj)) * kernel.f(r) * c * c);
  });
  double T = 0;
  for (int r = 0; r < rows; ++r) T += share[r];
  return {C, 1.0 / T, sa / st};
}

class PairTension final : public Term {
 public:
  PairTension(const Scene& scene, ParticleArrays& P)
      : cal_(calibrate(lattice_kernel(scene))),
        inv_bulk_colour_(1.0 / lattice_bulk_colour(lattice_kernel(scene))),
        inv_w0_(1.0 / Kernel(scene.derived.h, scene.kernel).w(scene.d0)),
        inv_wbb_(1.0 / Kernel(scene.derived.h, scene.kernel).w(kBandBulk * scene.d0)),
        colour_(P.add_field("colour")),
        n_(P),
        delta_(P.add_field("surface_delta")),
        share_(P.add_field("surface_share")),
        lambda_(P.add_field("surface_lambda")) {}

  TermNeeds needs() const override { return {.fluid_lists = true}; }

  void fields(TermContext& c) override {
    ParticleArrays& P = c.P;
    colour(P, c.nl, P.field(colour_).data(), &close_, inv_w0_);
    c.ghosts.refresh(P, {{&P.field(colour_), Parity::Even}});
    n_.compute(c, P.field(colour_).data(), kThreshold / c.mp.h, 1.0);
    interface_delta(P, c.nl, n_, deficiencies(P), cal_.C, Kernel(c.mp.h, c.mp.kernel),
                    P.field(delta_).data());
    shares(P, c.mp.d0);
    c.ghosts.refresh(P, {{&P.field(delta_), Parity::Even}, {&P.field(share_), Parity::Even}});
    lambdas(c);
    c.ghosts.refresh(P, {{&P.field(lambda_), Parity::Even}});
  }

  // a_i += sum_j F_ij / m_i: the band's attraction and core, and the bulk core.
  void rates(TermContext& c, double* ydot) override {
    const ParticleArrays& P = c.P;
    const std::size_t nf = P.nf;
    const double* delta = P.field(delta_).data();
    const double bulk = kBulkCore * c.mp.sigma;  // [N/m]
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      Eigen::Vector2d f{0.0, 0.0};
      if (delta[i] != 0.0)
        f = band_force(c, i);
      else if (close_[i])
        f = bulk_force(c, i, bulk);
      ydot[2 * nf + i] += f.x() / P.m[i];
      ydot[3 * nf + i] += f.y() / P.m[i];
    }
  }

  double step_bound(const ModelParams& mp, const IntegratorSpec& ig) const override {
    return capillary_bound(mp, ig, kStep);
  }

 private:
  // Every particle's colour_deficiency (the ghosts' from their refreshed colour; the walls', 1, 0).
  const double* deficiencies(const ParticleArrays& P) {
    const double* colour = P.field(colour_).data();
    deficiency_.resize(P.size());
    const double inv_bulk = inv_bulk_colour_;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.size(); ++i)
      deficiency_[i] = colour_deficiency(colour[i], inv_bulk);
    return deficiency_.data();
  }

  // b_i = a_i^(2/3), a_i = V_i delta_i / d0.
  void shares(ParticleArrays& P, double d0) const {
    const double* delta = P.field(delta_).data();
    double* b = P.field(share_).data();
    const double inv_d0 = 1.0 / d0;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nf; ++i) {
      const double a = P.vol[i] * delta[i] * inv_d0;
      b[i] = a != 0.0 ? std::cbrt(a * a) : 0.0;  // the bulk's without a cube root
    }
  }

  // tau_i and lambda_i, keeping each band pair's attraction over r in pair_w_ for the rates (0 for
  // a pair that does not attract: a neighbour outside the band, a wall, i itself, or normals that
  // face apart; the bulk's entries are not written). The core's virial kappa_i counts: where the
  // core pushes a disordered band apart along the surface it takes tension away, which lambda_i =
  // (a_i + kappa_i / k) / tau_i gives back (without it the square drop held 0.91 sigma/R at L/40).
  void lambdas(TermContext& c) {
    ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const double* nx = P.field(n_.x).data();
    const double* ny = P.field(n_.y).data();
    const double* delta = P.field(delta_).data();
    const double* b = P.field(share_).data();
    double* lam = P.field(lambda_).data();
    pair_w_.resize(nl.j.size());
    double* wr = pair_w_.data();
    const double lo = kLambdaLow * cal_.lambda_flat, hi = kLambdaHigh * cal_.lambda_flat;
    const double inv_h = 1.0 / c.mp.h, inv_d0 = 1.0 / c.mp.d0, d0h = c.mp.d0 * inv_h;
    const double inv_w0 = inv_w0_, inv_k = 1.0 / cal_.k;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nf; ++i) {
      lam[i] = 0.0;
      if (delta[i] == 0.0) continue;
      double tau = 0, kappa = 0;  // over the pairs facing the same way (not across a thin sheet)
      for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
        const std::uint32_t j = nl.j[q];
        wr[q] = 0.0;
        if (!band_pair(P, delta, i, j)) continue;
        if (!(nx[i] * nx[j] + ny[i] * ny[j] > 0)) continue;
        // Square roots, not std::hypot, whose overflow guard cost a tenth of an evaluation.
        const double dx = P.x[j] - P.x[i], dy = P.y[j] - P.y[i], r = std::sqrt(dx * dx + dy * dy);
        const double mx = nx[i] + nx[j], my = ny[i] + ny[j];
        const double cn = (mx * dx + my * dy) / (std::sqrt(mx * mx + my * my) * r);
        const double t2 = 1.0 - cn * cn;
        const double w = pair_attraction(b[i] * b[j], t2, r * inv_h, d0h);
        wr[q] = w / r;
        tau += w * pair_virial(r * inv_d0, t2);
        kappa += band_core(b[i] * b[j], nl.w[q] * inv_w0, d0h) * pair_virial(r * inv_d0, t2);
      }
      lam[i] = pair_lambda_clipped(P.vol[i] * delta[i] * inv_d0 + kappa * inv_k, tau, lo, hi);
    }
  }

  // j is neither i nor a wall (other_fluid), and in the band (band_pair).
  static bool other_fluid(const ParticleArrays& P, std::size_t i, std::uint32_t j) {
    return j != i && !(j >= P.nf && j < P.nf + P.nw);
  }
  static bool band_pair(const ParticleArrays& P, const double* delta, std::size_t i,
                        std::uint32_t j) {
    return other_fluid(P, i, j) && delta[j] != 0.0;
  }
  // The bulk core's W_ij / W(r0) for the pair, w = W_ij: r0 = d0 between two bulk particles,
  // kBandBulk d0 between the band and the bulk, none (0) between two band particles or with a wall.
  // kBandBulk <= 1, so a pair not closer than d0 (most of any list) is never pushed: tested first.
  double bulk_core_ratio(const ParticleArrays& P, const double* delta, std::size_t i,
                         std::uint32_t j, double w) const {
    if (!(w * inv_w0_ > 1.0) || !other_fluid(P, i, j)) return 0.0;
    const bool band_i = delta[i] != 0.0, band_j = delta[j] != 0.0;
    if (band_i == band_j) return band_i ? 0.0 : w * inv_w0_;
    return w * inv_wbb_;
  }
  // The band's core in units of sigma, at least the bulk core's.
  static double band_core(double bb, double w_ratio, double d0h) {
    const double profile = core_profile(w_ratio);
    return std::max(bb * profile * d0h * d0h, kBulkCore * profile);
  }

  Eigen::Vector2d band_force(const TermContext& c, std::size_t i) const {
    const ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const double* delta = P.field(delta_).data();
    const double* b = P.field(share_).data();
    const double* lam = P.field(lambda_).data();
    const double* wr = pair_w_.data();
    const double K = 0.5 * cal_.k * c.mp.sigma, d0h = c.mp.d0 / c.mp.h, sigma = c.mp.sigma;
    double fx = 0, fy = 0;
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      if (!band_pair(P, delta, i, j)) {
        const double ratio = bulk_core_ratio(P, delta, i, j, nl.w[q]);
        if (ratio > 1.0) add_core_push(P, i, j, kBulkCore * sigma, ratio, fx, fy);
        continue;
      }
      const double dx = P.x[j] - P.x[i], dy = P.y[j] - P.y[i];
      double f = K * wr[q] * (lam[i] + lam[j]);  // attraction / r
      const double core = band_core(b[i] * b[j], nl.w[q] * inv_w0_, d0h);
      if (core > 0) f -= sigma * core / std::sqrt(dx * dx + dy * dy);  // closer than d0
      fx += f * dx;
      fy += f * dy;
    }
    return {fx, fy};
  }

  Eigen::Vector2d bulk_force(const TermContext& c, std::size_t i, double bulk) const {
    const ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const double* delta = P.field(delta_).data();
    double fx = 0, fy = 0;
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const double ratio = bulk_core_ratio(P, delta, i, nl.j[q], nl.w[q]);
      if (ratio > 1.0) add_core_push(P, i, nl.j[q], bulk, ratio, fx, fy);
    }
    return {fx, fy};
  }

  // The push on i from j of scale core_profile(ratio) [N/m].
  static void add_core_push(const ParticleArrays& P, std::size_t i, std::uint32_t j, double scale,
                            double ratio, double& fx, double& fy) {
    const double dx = P.x[j] - P.x[i], dy = P.y[j] - P.y[i];
    const double f = -scale * core_profile(ratio) / std::sqrt(dx * dx + dy * dy);
    fx += f * dx;
    fy += f * dy;
  }

  Calibration cal_;
  double inv_bulk_colour_, inv_w0_, inv_wbb_;  // 1 / the lattice bulk's colour, W(d0), W(r_bb)
  ParticleArrays::FieldId colour_;
  Normals n_;
  ParticleArrays::FieldId delta_, share_, lambda_;
  std::vector<double> deficiency_;   // each particle's, by index
  std::vector<double> pair_w_;       // each pair's attraction over r, by list entry
  std::vector<std::uint8_t> close_;  // fluid particle i has a pair closer than d0
};

}  // namespace

std::unique_ptr<Term> make_pair_tension(const Scene& s, ParticleArrays& P) {
  return std::make_unique<PairTension>(s, P);
}

}  // namespace crownsph::surface
