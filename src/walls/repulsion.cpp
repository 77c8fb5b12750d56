// Wall repulsion (beyond MODEL.md; docs/model.md, "Walls that never leak"): a fluid particle
// closer than r0 = range d0 to a wall line is pushed back along the wall's normal by
//   a = c^2 [(r0/r)^12 - (r0/r)^4] / r,   r < r0,
// the short-range boundary force of Monaghan (1994) with its strength set by the speed of sound,
// so that it stops any particle slower than c. The lattice puts the fluid at d0 from every wall
// line and the R/I walls of MODEL.md section 3 keep it there at rest, so with range 0.5 the force
// acts only on a particle on its way through a wall: the hydrostatic tank never feels it.
// Keys: physics.wall_repulsion (on/off; on wherever the scene has a wall), wall_repulsion_range
// [d0]. Step bound: force_coeff sqrt(h / a_max), like the force bound (MODEL.md section 4).
#include <algorithm>
#include <cmath>

#include "crownsph/terms/term.hpp"

namespace crownsph {

namespace {

struct Settings : TermSettings {
  bool on = true;
  double range = 0.5;  // r0 / d0
};

class WallRepulsion final : public Term {
 public:
  explicit WallRepulsion(const Settings& s) : s_(s) {}

  void rates(TermContext& c, double* ydot) override {
    const ParticleArrays& P = c.P;
    const std::size_t nf = P.nf;
    const WallLines& w = c.mp.walls;
    const double r0 = s_.range * c.mp.d0, c2 = c.mp.c * c.mp.c;
    // The acceleration [m/s^2] at distance r from a wall line, along its inward normal. Past the
    // line (r <= 0) the state is already wrong; the force stays finite there.
    auto push = [r0, c2](double r) {
      if (!(r < r0)) return 0.0;
      const double rr = std::max(r, 0.05 * r0), q = r0 / rr, q4 = q * q * q * q;
      return c2 * (q4 * q4 * q4 - q4) / rr;
    };
    double a_max = 0.0;
#pragma omp parallel for schedule(static) reduction(max : a_max)
    for (std::size_t i = 0; i < nf; ++i) {
      const double ax = push(P.x[i] - w.left) - push(w.right - P.x[i]);
      const double ay = push(P.y[i] - w.bottom) - push(w.top - P.y[i]);
      ydot[2 * nf + i] += ax;
      ydot[3 * nf + i] += ay;
      a_max = std::max(a_max, std::hypot(ax, ay));
    }
    a_max_ = a_max;
    if (a_max > 0) ++pushes_;
  }

  double step_bound(const ModelParams& mp, const IntegratorSpec& ig) const override {
    return a_max_ > 0 ? ig.force_coeff * std::sqrt(mp.h / a_max_)
                      : std::numeric_limits<double>::infinity();
  }

  // Evaluations in which it pushed some particle (0 in a run that never came near a wall).
  std::vector<std::pair<std::string, long>> counters() const override {
    return {{"evaluations_pushing", pushes_}};
  }

 private:
  Settings s_;
  double a_max_ = 0.0;  // the largest push of the last evaluation [m/s^2]
  long pushes_ = 0;
};

std::shared_ptr<const TermSettings> read(KeyReader& k) {
  auto s = std::make_shared<Settings>();
  s->on = k.boolean("wall_repulsion", true);
  s->range = k.in_range("wall_repulsion_range", s->range, 0.05, 1.0);
  return s;
}

std::pair<std::string, std::string> off(const Scene& scene, const TermSettings& t) {
  if (!static_cast<const Settings&>(t).on)
    return {"wall_repulsion", "physics.wall_repulsion = false"};
  const auto& d = scene.domain;
  if (!(d.wall_bottom || d.wall_left || d.wall_right || d.wall_top))
    return {"wall_repulsion", "a domain without walls"};
  return {};
}

std::unique_ptr<Term> make(const TermSettings& t, const Scene& /*scene*/, ParticleArrays& /*P*/) {
  return std::make_unique<WallRepulsion>(static_cast<const Settings&>(t));
}

}  // namespace

extern const TermType kWallRepulsionTerm{
    "wall_repulsion", "wall_repulsion", read, off, {"wall_repulsion_range"}, make};

}  // namespace crownsph
