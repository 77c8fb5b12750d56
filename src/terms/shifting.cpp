// Particle shifting as a transport velocity inside f (beyond MODEL.md; docs/model.md, "Particle
// shifting"): the particles move with u_i + du_i instead of u_i, where du_i is a smooth function
// of the state, so the model stays an ODE and every integrator keeps its order (a post-step
// displacement would not). The form is the delta+-SPH shift of Sun, Colagrossi, Marrone & Zhang
// (2017, CMAME 315:25) written as a velocity: their displacement per step,
// CFL Ma (2h)^2 sum(...), over the step CFL h / c, is the velocity 4 h U sum(...) with U = Ma c:
//   du_i = -A h U P_i sum_j V_j [1 + R (W_ij / W(d0))^4] grad_i W_ij,   R = 0.2,
// capped at |du_i| <= U. The sum runs over every neighbour (fluid, walls, images), so a wall is
// no free surface to it. P_i handles free surfaces by the smallest eigenvalue lambda_i of the
// renormalisation matrix M_i = sum_j V_j r_ji (x) grad_i W_ij (Marrone et al. 2010): 1 inside,
// about 0.5 at a flat free surface, near 0 at an isolated particle:
//   P_i = a(lambda) [I - (1 - b(lambda)) n n^T],  n the eigenvector of lambda_i (the normal),
//   a = smoothstep over [0.2, 0.4] (no shift at isolated particles and thin filaments),
//   b = smoothstep over [0.75, 0.9] (only tangential shifts in the rows next to a surface),
// both C1, so that f stays smooth. With physics.shifting_ale (default on) the moving particle
// carries the ALE terms of the material derivative along du (Lind et al. 2012's Taylor
// correction as a rate): drho_i/dt += du_i . grad rho_i, du_i/dt += (du_i . grad) u_i, with the
// difference gradients sum_j V_j (phi_j - phi_i) grad_i W_ij (rho over the fluid only, u over
// every neighbour: wall particles carry the no-slip velocity).
// Keys: physics.shifting = "none" | "delta_plus", shifting_coefficient A [-] (default 4, Sun et
// al.'s), shifting_speed U [m/s] (default c / 10: Mach 0.1, the weakly compressible design
// speed), shifting_ale (on/off). Step bound "shifting": viscous_coeff h^2 / (A h U), the
// bound of a diffusion of the particle positions with coefficient A h U.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "crownsph/terms/term.hpp"

namespace crownsph {

namespace {

struct Settings : TermSettings {
  std::string form = "none";
  double coefficient = 4.0;
  double speed = 0.0;  // 0: c / 10, set when the term is made
  bool ale = true;
};

constexpr double kTensileR = 0.2;  // Sun et al. 2017's anti-pairing term
// 0 below lo, 1 above hi, and infinitely differentiable everywhere (exp(-1/t) / (exp(-1/t) +
// exp(-1/(1-t)))): a C1 ramp cost the fifth- to eighth-order tables their order on the
// elliptical drop (tests/test_integrators.cpp), whose particles cross the ramps' ends.
double ramp(double x, double lo, double hi) {
  const double t = (x - lo) / (hi - lo);
  if (!(t > 0.0)) return 0.0;
  if (t >= 1.0) return 1.0;
  const double a = std::exp(-1.0 / t), b = std::exp(-1.0 / (1.0 - t));
  return a / (a + b);
}

class Shifting final : public Term {
 public:
  Shifting(const Settings& s, double speed, double h, double w_d0)
      : s_(s),
        inv_speed2_(1.0 / (speed * speed)),
        d_(s.coefficient * h * speed),
        inv_w_d0_(1.0 / w_d0) {}

  // Its pair sums come from the fused pair loop (forces.cpp, term.hpp's kShiftSums), which reads
  // each pair's positions and kernel values once for every term.
  unsigned pair_bits() const override { return kPairShift; }
  void coefficients(PairCoefficients& c) const override {
    c.shift_r = kTensileR;
    c.shift_inv_w_d0 = inv_w_d0_;
    c.shift_sums = &sums_;
  }

  void rates(TermContext& c, double* ydot) override {
    const std::size_t nf = c.P.nf;
    long surface = 0;
#pragma omp parallel for schedule(static) reduction(+ : surface)
    for (std::size_t i = 0; i < nf; ++i) {
      const Sums a = sums(sums_.data() + kShiftSums * i);
      const Eigen::Vector2d du = shift(a, surface);
      ydot[i] += du.x();
      ydot[nf + i] += du.y();
      if (!s_.ale) continue;
      ydot[2 * nf + i] += du.dot(a.grad_u);
      ydot[3 * nf + i] += du.dot(a.grad_v);
      ydot[4 * nf + i] += du.dot(a.grad_rho);
    }
    surface_ += surface;
  }

  double step_bound(const ModelParams& mp, const IntegratorSpec& ig) const override {
    return ig.viscous_coeff * mp.h * mp.h / d_;
  }

  // Particle evaluations with only a tangential (or no) shift: near a free surface.
  std::vector<std::pair<std::string, long>> counters() const override {
    return {{"surface_evaluations", surface_}};
  }

 private:
  struct Sums {
    Eigen::Matrix2d m;  // M_i
    Eigen::Vector2d shift, grad_rho, grad_u, grad_v;
  };

  static Sums sums(const double* s) {
    Sums a;
    a.m << s[0], s[1], s[1], s[2];
    a.shift = {s[3], s[4]};
    a.grad_u = {s[5], s[6]};
    a.grad_v = {s[7], s[8]};
    a.grad_rho = {s[9], s[10]};
    return a;
  }

  // du_i from its sums: the free-surface projection, then the cap |du| < U. The eigenvalues
  // and the smallest one's eigenvector of M (symmetric, 2 x 2) in closed form.
  Eigen::Vector2d shift(const Sums& a, long& surface) const {
    const Eigen::Vector2d du = -d_ * a.shift;
    const double mxx = a.m(0, 0), myy = a.m(1, 1), mxy = a.m(0, 1);  // symmetric
    const double mean = 0.5 * (mxx + myy), radius = std::hypot(0.5 * (mxx - myy), mxy);
    const double lambda = mean - radius;
    const double interior = ramp(lambda, 0.75, 0.9);
    Eigen::Vector2d out = interior * du;
    if (interior < 1.0) {
      ++surface;
      // The normal is the eigenvector of lambda, (M - lambda I) n = 0: the longer of the two
      // rows' orthogonal vectors. It turns fast where the two eigenvalues are close (a corner,
      // a droplet), so the tangential part is kept only where they differ by 0.1 to 0.3 (a flat
      // surface: 0.5); without a normal the particle is not shifted.
      const Eigen::Vector2d n1(mxy, lambda - mxx), n2(lambda - myy, mxy);
      const Eigen::Vector2d n = n1.squaredNorm() > n2.squaredNorm() ? n1 : n2;
      const double nn = n.squaredNorm(), clear = ramp(2.0 * radius, 0.1, 0.3);
      if (nn > 0 && clear > 0) out += (1.0 - interior) * clear * (du - (n.dot(du) / nn) * n);
    }
    out *= ramp(lambda, 0.2, 0.4);  // no shift at isolated particles, thin filaments
    // A smooth cap: |du| < U, and du within 0.5 % of the uncapped value where |du| < U / 10.
    return out / std::sqrt(1.0 + out.squaredNorm() * inv_speed2_);
  }

  Settings s_;
  double inv_speed2_, d_, inv_w_d0_;  // 1 / U^2 [s^2/m^2], A h U [m^2/s], 1 / W(d0) [m^2]
  mutable std::vector<double> sums_;  // the pair loop's sums, kShiftSums per fluid particle
  long surface_ = 0;
};

std::shared_ptr<const TermSettings> read(KeyReader& k) {
  auto s = std::make_shared<Settings>();
  s->form = k.choice("shifting", "none", {"none", "delta_plus"});
  if (s->form != "none" && k.scene().domain.axisymmetric)  // its ALE sums read the ring form's rho
    k.fail("shifting", "not yet in an axisymmetric scene (docs/model.md): use \"none\"");
  s->coefficient = k.positive("shifting_coefficient", s->coefficient);
  if (k.has("shifting_speed")) s->speed = k.positive("shifting_speed", 1.0);
  s->ale = k.boolean("shifting_ale", s->ale);
  return s;
}

std::pair<std::string, std::string> off(const Scene& scene, const TermSettings& t) {
  if (static_cast<const Settings&>(t).form == "none")
    return {"shifting", "physics.shifting = \"none\""};
  // XSPH (9) changes the transport velocity too: two corrections of it would model it twice.
  if (scene.term_on("xsph"))
    scene.fail("physics.shifting",
               "particle shifting replaces XSPH (9): set physics.xsph = false, or shifting = "
               "\"none\"");
  return {};
}

std::unique_ptr<Term> make(const TermSettings& t, const Scene& scene, ParticleArrays& /*P*/) {
  const auto& s = static_cast<const Settings&>(t);
  const double h = scene.h_over_d0 * scene.d0;
  const double speed = s.speed > 0 ? s.speed : 0.1 * scene.fluid.c;
  return std::make_unique<Shifting>(s, speed, h, Kernel(h, scene.kernel).w(scene.d0));
}

}  // namespace

extern const TermType kShiftingTerm{
    "shifting", "shifting", read, off, {"shifting_coefficient", "shifting_speed", "shifting_ale"},
    make};

}  // namespace crownsph
