// MODEL.md section 3: R- and I-particle values from the fluid, every evaluation.
#include "crownsph/walls.hpp"

#include <algorithm>
#include <cmath>

namespace crownsph {

namespace {

struct Shepard {
  double p = 0, u = 0, v = 0;
  bool wet = false;  // any fluid within reach
};

// Shepard interpolation (11) of p, u, v over the fluid (and fluid images) near a point.
template <class ForEach>
Shepard shepard(const ParticleArrays& P, ForEach&& for_each) {
  double sw = 0, sp = 0, su = 0, sv = 0;
  for_each([&](std::uint32_t j, double w) {
    if (P.kind[j] != Kind::Fluid) return;
    const double vw = P.vol[j] * w;
    sw += vw;
    sp += vw * P.p[j];
    su += vw * P.u[j];
    sv += vw * P.v[j];
  });
  Shepard s;
  if (sw > 0) s = {sp / sw, su / sw, sv / sw, true};  // dry wall: p = 0, u = 0
  return s;
}

}  // namespace

void update_walls(ParticleArrays& P, const WallSet& walls, const NeighbourList& nl,
                  const NeighbourList& probes, const ModelParams& mp) {
  const std::size_t nf = P.nf, nw = P.nw;
  // R-particles first: the I-particles extrapolate through them.
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < nw; ++k) {
    if (walls.kind[k] != Kind::WallR) continue;
    const std::size_t i = nf + k;
    const Shepard s = shepard(P, [&](auto&& f) {
      for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) f(nl.j[q], nl.w[q]);
    });
    P.p[i] = s.p;
    P.u[i] = walls.u[k];  // no slip: the wall's velocity
    P.v[i] = walls.v[k];
  }
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < nw; ++k) {
    if (walls.kind[k] != Kind::WallI) continue;
    const std::size_t i = nf + k;
    const Shepard s = shepard(P, [&](auto&& f) {
      for (std::uint32_t q = probes.first[k]; q < probes.last[k]; ++q) f(probes.j[q], probes.w[q]);
    });
    const double a = 1.0 + walls.ratio[k];  // L_I = L_F + (1 + d_I/d_F)(L_R - L_F)
    const std::size_t r = nf + static_cast<std::size_t>(walls.foot[k]);
    P.p[i] = s.p + a * (P.p[r] - s.p);
    P.u[i] = s.u + a * (P.u[r] - s.u);
    P.v[i] = s.v + a * (P.v[r] - s.v);
  }
  for (std::size_t i = nf; i < nf + nw; ++i) {
    // Without wall tension a wall pushes and never pulls: under tension (p < 0) the fluid
    // next to it is otherwise drawn into the fixed wall lattice (docs/reproduction.md, case 1).
    if (!mp.wall_tension) P.p[i] = std::max(P.p[i], 0.0);
    P.rho[i] = mp.rho_of_p(P.p[i]);
    P.vol[i] = P.m[i] / P.rho[i];
  }
}

}  // namespace crownsph
