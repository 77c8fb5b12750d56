#include "crownsph/ghosts.hpp"

#include <cmath>

#include "crownsph/particles.hpp"

namespace crownsph {

// The transforms: each periodic axis gives shifts of -L, 0 and +L, and their combinations (the
// corner images of a doubly periodic box); a symmetry plane gives the mirror of each of those.
Ghosts::Ghosts(const GhostSpec& spec) : spec_(spec) {
  const double lx = spec.length_x(), ly = spec.length_y();
  for (int mirror = 0; mirror <= (spec.mirror_x0 ? 1 : 0); ++mirror)
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b) {
        if ((a != 0 && !spec.periodic_x) || (b != 0 && !spec.periodic_y)) continue;
        if (a == 0 && b == 0 && mirror == 0) continue;  // the identity
        transforms_.push_back({a * lx, b * ly, mirror == 1});
      }
}

void Ghosts::select(ParticleArrays& P, double reach) {
  const std::size_t base = P.nf + P.nw;
  source_.clear();
  sign_.clear();
  shift_x_.clear();
  shift_y_.clear();
  // A ghost is needed where its position lies within `reach` of the box the particles fill: x > 0
  // with a symmetry plane, the periodic interval on a periodic axis.
  auto near = [&](double x, double y) {
    if (spec_.mirror_x0 && x < -reach) return false;
    if (spec_.periodic_x && (x < spec_.x_min - reach || x >= spec_.x_max + reach)) return false;
    if (spec_.periodic_y && (y < spec_.y_min - reach || y >= spec_.y_max + reach)) return false;
    return true;
  };
  for (std::size_t t = 0; t < transforms_.size(); ++t) {
    const Transform& T = transforms_[t];
    for (std::size_t s = 0; s < base; ++s) {
      const double x = (T.mirror ? -P.x[s] : P.x[s]) + T.shift_x, y = P.y[s] + T.shift_y;
      if (near(x, y)) {
        source_.push_back(static_cast<std::uint32_t>(s));
        sign_.push_back(T.mirror ? -1.0 : 1.0);
        shift_x_.push_back(T.shift_x);
        shift_y_.push_back(T.shift_y);
      }
    }
  }
  P.ng = source_.size();
  if (P.size() > P.x.size()) P.resize(P.size());
  for (std::size_t g = 0; g < P.ng; ++g) {
    P.kind[base + g] = P.kind[source_[g]];
    P.m[base + g] = P.m[source_[g]];
  }
  refresh_state(P);
}

void Ghosts::place(ParticleArrays& P) const {
  const std::size_t base = P.nf + P.nw;
  for (std::size_t g = 0; g < source_.size(); ++g) {
    const std::size_t s = source_[g];
    P.x[base + g] = sign_[g] * P.x[s] + shift_x_[g];
    P.y[base + g] = P.y[s] + shift_y_[g];
  }
}

void Ghosts::refresh(ParticleArrays& P, std::initializer_list<Field> fields) const {
  const std::size_t base = P.nf + P.nw;
  for (const auto& [field, parity] : fields) {
    double* f = field->data();
    const std::size_t n = source_.size();
    if (parity == Parity::Odd)
      for (std::size_t g = 0; g < n; ++g) f[base + g] = sign_[g] * f[source_[g]];
    else
      for (std::size_t g = 0; g < n; ++g) f[base + g] = f[source_[g]];
  }
}

void Ghosts::refresh_state(ParticleArrays& P) const {
  if (source_.empty()) return;
  place(P);
  refresh(P, {{&P.u, Parity::Odd},
              {&P.v, Parity::Even},
              {&P.rho, Parity::Even},
              {&P.p, Parity::Even},
              {&P.vol, Parity::Even}});
}

double GhostSpec::wrap(int axis, double v) const {
  if (!periodic(axis)) return v;
  const double lo = axis == 0 ? x_min : y_min, hi = axis == 0 ? x_max : y_max, l = hi - lo;
  const double w = v - l * std::floor((v - lo) / l);
  return w >= hi ? w - l : w;  // rounding can land exactly on the upper side
}

}  // namespace crownsph
