// Physical viscosity (MODEL.md section 2): the velocity gradient, the deviatoric strain rate and
// tau = 2 mu eps added to the stress S of (8) ("stress", the model as written); or Morris, Fox &
// Zhu 1997's Laplacian of u, one pair sum ("morris": docs/validation.md, Poiseuille).
// Keys: physics.viscosity (on/off), viscous_form, deviatoric. Step bound: viscous (section 4).
// Axisymmetric scenes: each form adds its hoop part (the stress form its tau_theta,theta, which the
// model's hoop pass reads; Morris' form the Laplacian's hoop part; docs/model.md).
#include <cmath>

#include "crownsph/model/geometry.hpp"
#include "crownsph/terms/term.hpp"

namespace crownsph {

namespace {

struct Settings : TermSettings {
  bool on = true;
  bool morris = false;
  double deviatoric = 1.0 / 3.0;  // trace factor of the strain rate: 1/3 (paper) or 1/2 (2D)
};

class Viscosity final : public Term {
 public:
  explicit Viscosity(const Settings& s) : s_(s) {}

  // The stress form also needs the walls' velocity gradients, from all their neighbours.
  TermNeeds needs() const override {
    return {.fluid_lists = true, .wall_lists = !s_.morris, .stress = !s_.morris};
  }

  void fields(TermContext& c) override {
    if (!s_.morris) add_stress(c);
  }
  void rates(TermContext& c, double* ydot) override {
    if (s_.morris) add_laplacian(c, ydot);
  }

  double step_bound(const ModelParams& mp, const IntegratorSpec& ig) const override {
    return ig.viscous_coeff * mp.rho0 * mp.h * mp.h / mp.mu;
  }

 private:
  // tau = 2 mu (g_sym - deviatoric tr(g) I) of fluid and wall particles, added to S. In an
  // axisymmetric scene tr(g) includes u_r / r, and S_theta,theta gets tau_rr - 2 mu r d(u_r/r)/dr,
  // which is tau_theta,theta = 2 mu (u_r / r - deviatoric tr(g)) since g_rr - u_r/r = r
  // d(u_r/r)/dr: so the hoop force (tau_rr - tau_theta,theta) / r is 2 mu d(u_r/r)/dr, a difference
  // of neighbours' values (as in add_laplacian) rather than a particle's own u_r / r^2.
  void add_stress(TermContext& c) const {
    ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const std::size_t n = P.targets();
    const double dev = s_.deviatoric, two_mu = 2.0 * c.mp.mu, d0 = c.mp.d0;
    const bool axisymmetric = c.mp.axisymmetric;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      double gxx = 0, gxy = 0, gyx = 0, gyy = 0;  // g_ab = d u^a / d x^b
      double dqdr = 0;                            // axisymmetric: d(u_r/r)/dr
      const double ui = P.u[i], vi = P.v[i], xi = P.x[i], yi = P.y[i];
      const double qi = axisymmetric ? ui / signed_radius(xi, d0) : 0.0;
      for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
        const std::uint32_t j = nl.j[q];
        const double du = P.vol[j] * (P.u[j] - ui), dv = P.vol[j] * (P.v[j] - vi);
        const double gx = nl.f[q] * (xi - P.x[j]), gy = nl.f[q] * (yi - P.y[j]);
        gxx += du * gx;
        gxy += du * gy;
        gyx += dv * gx;
        gyy += dv * gy;
        if (axisymmetric) dqdr += P.vol[j] * (P.u[j] / signed_radius(P.x[j], d0) - qi) * gx;
      }
      const double hoop = axisymmetric ? ui / hoop_radius(xi, d0) : 0.0;  // u_r / r
      const double div = dev * (gxx + gyy + hoop);
      P.sxx[i] += two_mu * (gxx - div);
      P.syy[i] += two_mu * (gyy - div);
      P.sxy[i] += two_mu * 0.5 * (gxy + gyx);
      if (axisymmetric) P.stt[i] += two_mu * (gxx - div - hoop_radius(xi, d0) * dqdr);
    }
  }

  //   du_i/dt += sum_j m_j 2 mu (r_ij . grad_i W_ij) / (rho_i rho_j (r_ij^2 + eta^2)) u_ij
  // with eta^2 = 1e-4 h^2, which only keeps a coincident pair finite (F = W'/r is bounded for
  // both kernels). Morris et al.'s 0.01 h^2 weakens the Laplacian of a disordered flow by 1.1 %
  // (Wendland C2; cubic spline 1.0 %: the integral of r^3 W' r^2 / (r^2 + eta^2) against that of
  // r^3 W'), a bias that does not shrink with d0 at fixed h/d0: the Taylor-Green vortex decayed
  // 1.7 % too slowly by 2 s at 100^2 and 200^2 alike (docs/validation.md). On a lattice the sum
  // has its own error instead (cubic spline at 1.5 d0: +0.7 %; Wendland C2 at 1.75 d0: -0.6 %).
  // One pair sum of first differences, so it sees the odd-even velocity mode that the stress
  // form's two first derivatives miss.
  // In an axisymmetric scene it adds the cylindrical Laplacian's hoop part, mu / rho ((1/r)
  // du_r/dr - u_r/r^2, (1/r) du_z/dr), the first as d(u_r/r)/dr, which it equals: the SPH gradient
  // sum_j V_j (q_j - q_i) dW_ij/dr of q = u_r/r, smooth across the axis (u_r and r both change
  // sign in its image). Written as u_r/r^2 it acted on a particle's own u_r at the rate nu/r^2,
  // 4 nu/d0^2 at the first column, beyond the viscous step bound: the pipe broke at 0.13 s.
  static void add_laplacian(TermContext& c, double* ydot) {
    const ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const std::size_t nf = P.nf;
    const double eta2 = 1e-4 * c.mp.h * c.mp.h, two_mu = 2.0 * c.mp.mu, d0 = c.mp.d0;
    const bool axisymmetric = c.mp.axisymmetric;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      const double xi = P.x[i], yi = P.y[i], ui = P.u[i], vi = P.v[i], ri = P.rho[i];
      double ax = 0, ay = 0, dqdr = 0, dvdr = 0;
      const double qi = axisymmetric ? ui / signed_radius(xi, d0) : 0.0;
      for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
        const std::uint32_t j = nl.j[q];
        const double dx = xi - P.x[j], dy = yi - P.y[j], r2 = dx * dx + dy * dy;
        // r_ij . grad_i W_ij = F r^2 (the self pair has r = 0 and adds nothing)
        const double k = P.m[j] * nl.f[q] * r2 / (P.rho[j] * (r2 + eta2));
        ax += k * (ui - P.u[j]);
        ay += k * (vi - P.v[j]);
        if (axisymmetric) {
          const double g = P.vol[j] * nl.f[q] * dx;
          dqdr += g * (P.u[j] / signed_radius(P.x[j], d0) - qi);
          dvdr += g * (P.v[j] - vi);
        }
      }
      if (axisymmetric) {  // times 2 mu / rho below
        ax += 0.5 * dqdr;
        ay += 0.5 * dvdr / hoop_radius(xi, d0);
      }
      ydot[2 * nf + i] += two_mu / ri * ax;
      ydot[3 * nf + i] += two_mu / ri * ay;
    }
  }

  Settings s_;
};

std::shared_ptr<const TermSettings> read(KeyReader& k) {
  auto s = std::make_shared<Settings>();
  s->on = k.boolean("viscosity", true);
  s->morris = k.choice("viscous_form", "stress", {"stress", "morris"}) == "morris";
  s->deviatoric = k.choice("deviatoric", "paper", {"paper", "2d"}) == "paper" ? 1.0 / 3.0 : 0.5;
  k.unused("deviatoric", !s->morris, "viscous_form",
           "physics.viscous_form = \"morris\" (no trace part: a Laplacian of u)");
  return s;
}

std::pair<std::string, std::string> off(const Scene& scene, const TermSettings& t) {
  if (!static_cast<const Settings&>(t).on) return {"viscosity", "physics.viscosity = false"};
  if (!(scene.fluid.mu > 0)) return {"viscosity", "viscosity with fluid.mu = 0"};
  return {};
}

std::unique_ptr<Term> make(const TermSettings& t, const Scene& /*scene*/, ParticleArrays& /*P*/) {
  return std::make_unique<Viscosity>(static_cast<const Settings&>(t));
}

}  // namespace

extern const TermType kViscosityTerm{
    "viscosity", "viscous", read, off, {"viscous_form", "deviatoric"}, make};

}  // namespace crownsph
