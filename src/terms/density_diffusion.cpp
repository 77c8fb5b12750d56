// delta-SPH density diffusion (issue 17): a term D_i in the continuity equation (4) that moves
// each density towards its neighbours', continuous in the state (unlike the MLS
// re-initialisation (10), which jumps), so that the model stays an ODE.
//   D_i = 2 delta h c sum_j V_j psi_ij (r_ij . grad_i W_ij) / (r_ij^2 + eta^2),  eta^2 = 0.01 h^2
//   molteni (Molteni & Colagrossi 2009): psi_ij = rho_i - rho_j
//   fourtakas (Fourtakas et al. 2019): psi_ij = rho_i - rho_j - rho0 g.r_ij / c^2, less the
//     hydrostatic difference of (1), so that liquid at rest under gravity gets no diffusion
//   antuono (Antuono et al. 2010): psi_ij = rho_i - rho_j - (grad rho_i^L + grad rho_j^L).r_ij / 2
//     with the renormalised gradients of gradients() below; molteni's psi where the
//     renormalisation matrix is ill-conditioned (free surface, filaments).
// The sum runs over fluid particles and fluid ghosts only (docs/model.md: wall densities come
// from the equation of state of an interpolated pressure, not from (4)).
// Keys: physics.density_diffusion = "none" | "molteni" | "antuono" | "fourtakas", delta [-] in
// [0, 1]. It replaces the MLS re-initialisation (physics.mls then defaults to false).
#include <Eigen/Dense>
#include <cmath>

#include "crownsph/ghosts/ghosts.hpp"
#include "crownsph/terms/term.hpp"

namespace crownsph {

namespace {

enum class Form { Molteni, Antuono, Fourtakas };

struct Settings : TermSettings {
  std::string name = "none";
  Form form = Form::Molteni;
  double delta = 0.1;
};

class DensityDiffusion final : public Term {
 public:
  DensityDiffusion(const Settings& s, ParticleArrays& P) : s_(s) {
    if (s.form != Form::Antuono) return;
    gx_ = P.add_field("density_gradient_x");
    gy_ = P.add_field("density_gradient_y");
    ok_ = P.add_field("density_gradient_found");
  }

  TermNeeds needs() const override { return {.fluid_lists = true}; }

  void rates(TermContext& c, double* ydot) override {
    if (s_.form == Form::Antuono) {
      fallbacks_ += static_cast<long>(gradients(c));
      c.ghosts.refresh(c.P, {{&c.P.field(gx_), Parity::Odd},
                             {&c.P.field(gy_), Parity::Even},
                             {&c.P.field(ok_), Parity::Even}});
    }
    diffusion(c, ydot);
  }

  // Fluid particles that had no renormalised gradient (molteni's form instead), over the run.
  std::vector<std::pair<std::string, long>> counters() const override {
    if (s_.form != Form::Antuono) return {};
    return {{"gradient_fallbacks", fallbacks_}};
  }

 private:
  // The renormalised density gradient of every fluid particle; returns how many had none (an
  // ill-conditioned renormalisation matrix: free surface, filament).
  std::size_t gradients(TermContext& c) const {
    ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    double* gxo = P.field(gx_).data();
    double* gyo = P.field(gy_).data();
    double* oko = P.field(ok_).data();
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
      gxo[i] = gl.x();
      gyo[i] = gl.y();
      oko[i] = ok ? 1.0 : 0.0;
      fallbacks += ok ? 0 : 1;
    }
    return fallbacks;
  }

  // Adds D_i to drho/dt.
  void diffusion(TermContext& c, double* ydot) const {
    const ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const ModelParams& mp = c.mp;
    const std::size_t nf = P.nf;
    const double h = mp.h, eta2 = 0.01 * h * h, k = 2.0 * s_.delta * h * mp.c;
    const bool g_on = mp.gravity_on && s_.form == Form::Fourtakas;
    const double hx = g_on ? mp.rho0 * mp.gravity_x / (mp.c * mp.c) : 0.0;  // rho0 g / c^2
    const double hy = g_on ? mp.rho0 * mp.gravity / (mp.c * mp.c) : 0.0;
    const bool antuono = s_.form == Form::Antuono;
    const double* gx = antuono ? P.field(gx_).data() : nullptr;
    const double* gy = antuono ? P.field(gy_).data() : nullptr;
    const double* ok = antuono ? P.field(ok_).data() : nullptr;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      const double xi = P.x[i], yi = P.y[i], ri = P.rho[i];
      const bool ok_i = antuono && ok[i] != 0.0;
      double d = 0;
      for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
        const std::uint32_t j = nl.j[q];
        if (P.kind[j] != Kind::Fluid) continue;
        const double xij = xi - P.x[j], yij = yi - P.y[j], r2 = xij * xij + yij * yij;
        double psi = ri - P.rho[j] - (hx * xij + hy * yij);
        if (ok_i && ok[j] != 0.0) psi -= 0.5 * ((gx[i] + gx[j]) * xij + (gy[i] + gy[j]) * yij);
        d += P.vol[j] * psi * nl.f[q] * r2 / (r2 + eta2);  // r_ij . grad_i W_ij = F r^2
      }
      ydot[4 * nf + i] += k * d;
    }
  }

  Settings s_;
  ParticleArrays::FieldId gx_ = 0, gy_ = 0, ok_ = 0;
  long fallbacks_ = 0;
};

std::shared_ptr<const TermSettings> read(KeyReader& k) {
  auto s = std::make_shared<Settings>();
  s->name = k.choice("density_diffusion", "none", {"none", "molteni", "antuono", "fourtakas"});
  s->form = s->name == "antuono"     ? Form::Antuono
            : s->name == "fourtakas" ? Form::Fourtakas
                                     : Form::Molteni;
  s->delta = k.in_range("delta", s->delta, 0.0, 1.0);
  s->replaces_mls = s->name != "none";
  return s;
}

std::pair<std::string, std::string> off(const Scene& /*scene*/, const TermSettings& t) {
  if (static_cast<const Settings&>(t).name == "none")
    return {"density_diffusion", "physics.density_diffusion = \"none\""};
  return {};
}

std::unique_ptr<Term> make(const TermSettings& t, const Scene& /*scene*/, ParticleArrays& P) {
  return std::make_unique<DensityDiffusion>(static_cast<const Settings&>(t), P);
}

}  // namespace

extern const TermType kDensityDiffusionTerm{"density_diffusion", "", read, off, {"delta"}, make};

}  // namespace crownsph
