// physics.surface_form = "csf": Morris' (2000) continuum surface force, a_i += sigma kappa_i
// delta_i n^_i / rho_i, with the flat delta delta_i = |n_i| / (the band integral of a flat face),
// normals where |n| > 0.03 / h, and the curvature smoothed by six Shepard passes (docs/model.md).
// Those are cases/square_drop.toml's settings: +1.3 % of sigma/R at L/80 (docs/validation.md).
#include <algorithm>

#include "crownsph/ghosts/ghosts.hpp"
#include "crownsph/terms/surface/surface.hpp"

namespace crownsph::surface {
namespace {

constexpr double kThreshold = 0.03;  // zeta h: at MODEL.md's 0.01 the bulk's noise gets normals
constexpr int kSmoothing = 6;        // without it a particle leaves the square drop at 7 ms

class Csf final : public Term {
 public:
  Csf(const Scene& scene, ParticleArrays& P)
      : scale_(1.0 / flat_surface_band_integral(lattice_kernel(scene), kThreshold)),
        colour_(P.add_field("colour")),
        n_(P),
        kappa_(P.add_field("curvature")),
        kappa_prev_(P.add_field("curvature_before_smoothing")) {}

  TermNeeds needs() const override { return {.fluid_lists = true}; }

  void fields(TermContext& c) override {
    ParticleArrays& P = c.P;
    colour(P, c.nl, P.field(colour_).data());
    c.ghosts.refresh(P, {{&P.field(colour_), Parity::Even}});
    n_.compute(c, P.field(colour_).data(), kThreshold / c.mp.h, scale_);
    curvature(c);
    for (int k = 0; k < kSmoothing; ++k) {
      c.ghosts.refresh(P, {{&P.field(kappa_), Parity::Even}});
      smooth_curvature(c);
    }
  }

  void rates(TermContext& c, double* ydot) override {
    const ParticleArrays& P = c.P;
    const std::size_t nf = P.nf;
    const double* nx = P.field(n_.x).data();
    const double* ny = P.field(n_.y).data();
    const double* delta = P.field(n_.magnitude).data();
    const double* kappa = P.field(kappa_).data();
    const double sigma = c.mp.sigma;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      const double k = sigma * kappa[i] * delta[i] / P.rho[i];
      ydot[2 * nf + i] += k * nx[i];
      ydot[3 * nf + i] += k * ny[i];
    }
  }

  double step_bound(const ModelParams& mp, const IntegratorSpec& ig) const override {
    return capillary_bound(mp, ig, 1.0);
  }

 private:
  // kappa_i = -sum_j V_j (n^_j - n^_i).grad W_ij / sum_j V_j W_ij over the particles j that have a
  // normal (Morris 2000's correction for the support truncated at the surface).
  void curvature(TermContext& c) const {
    ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const double* nx = P.field(n_.x).data();
    const double* ny = P.field(n_.y).data();
    const double* nmag = P.field(n_.magnitude).data();
    double* kappa = P.field(kappa_).data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nf; ++i) {
      if (nmag[i] == 0.0) {
        kappa[i] = 0.0;
        continue;
      }
      double div = 0, norm = 0;
      const double xi = P.x[i], yi = P.y[i];
      for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
        const std::uint32_t j = nl.j[q];
        if (nmag[j] == 0.0) continue;  // walls have none
        const double gx = nl.f[q] * (xi - P.x[j]), gy = nl.f[q] * (yi - P.y[j]);
        div += P.vol[j] * ((nx[j] - nx[i]) * gx + (ny[j] - ny[i]) * gy);
        norm += P.vol[j] * nl.w[q];
      }
      kappa[i] = norm > 0 ? -div / norm : 0.0;
    }
  }

  // One pass of kappa_i <- sum_j V_j W_ij kappa_j / sum_j V_j W_ij over the particles j (self
  // included) that have a normal; needs the ghosts' curvature.
  void smooth_curvature(TermContext& c) const {
    ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    std::vector<double>& kv = P.field(kappa_);
    std::vector<double>& prev = P.field(kappa_prev_);
    std::copy(kv.begin(), kv.begin() + static_cast<std::ptrdiff_t>(P.size()), prev.begin());
    const double* nmag = P.field(n_.magnitude).data();
    double* kappa = kv.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nf; ++i) {
      if (nmag[i] == 0.0) continue;
      double sk = 0, sw = 0;
      for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
        const std::uint32_t j = nl.j[q];
        if (nmag[j] == 0.0) continue;
        const double vw = P.vol[j] * nl.w[q];
        sk += vw * prev[j];
        sw += vw;
      }
      kappa[i] = sk / sw;  // sw > 0: i itself has a normal
    }
  }

  double scale_;  // 1 / the flat face's band integral
  ParticleArrays::FieldId colour_;
  Normals n_;
  ParticleArrays::FieldId kappa_, kappa_prev_;
};

}  // namespace

std::unique_ptr<Term> make_csf(const Scene& s, ParticleArrays& P) {
  return std::make_unique<Csf>(s, P);
}

}  // namespace crownsph::surface
