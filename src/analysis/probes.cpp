#include "crownsph/analysis/probes.hpp"

#include <algorithm>
#include <cmath>

namespace crownsph {

Probes::Probes(const std::vector<ProbeSpec>& specs, double d0, const Kernel& kernel)
    : kernel_(kernel) {
  first_.push_back(0);
  for (const ProbeSpec& s : specs) {
    const double len = std::hypot(s.to[0] - s.from[0], s.to[1] - s.from[1]);
    const auto n = static_cast<std::size_t>(std::ceil(len / (0.5 * d0))) + 1;  // ends included
    for (std::size_t k = 0; k < n; ++k) {
      const double t = n > 1 ? static_cast<double>(k) / static_cast<double>(n - 1) : 0.0;
      sx_.push_back(s.from[0] + t * (s.to[0] - s.from[0]));
      sy_.push_back(s.from[1] + t * (s.to[1] - s.from[1]));
    }
    first_.push_back(sx_.size());
  }
}

std::vector<double> Probes::sums(const ProbeField& f) const {
  std::vector<double> s(2 * sx_.size(), 0.0);
  const GhostSpec& g = f.ghosts;
  const double reach = kernel_.support();
  const double gx = f.mp.gravity_on ? f.mp.gravity_x : 0.0,
               gy = f.mp.gravity_on ? f.mp.gravity : 0.0;
  auto nearest = [&g](int axis, double d) {  // the nearest periodic image's offset
    return g.periodic(axis) ? d - g.length(axis) * std::round(d / g.length(axis)) : d;
  };
  for (std::size_t k = 0; k + 1 < first_.size(); ++k) {
    const std::size_t a = first_[k], b = first_[k + 1];
    const double cx = 0.5 * (sx_[a] + sx_[b - 1]), cy = 0.5 * (sy_[a] + sy_[b - 1]);
    const double rx = 0.5 * std::abs(sx_[b - 1] - sx_[a]) + reach;  // the probe's box
    const double ry = 0.5 * std::abs(sy_[b - 1] - sy_[a]) + reach;
    for (std::size_t i = 0; i < f.n; ++i) {
      const double p = f.mp.p_of_rho(f.rho[i]);  // (1)
      for (int image = 0; image < (g.mirror_x0 ? 2 : 1); ++image) {
        const double xi = image == 0 ? f.x[i] : -f.x[i];
        if (std::abs(nearest(0, cx - xi)) >= rx || std::abs(nearest(1, cy - f.y[i])) >= ry)
          continue;
        for (std::size_t q = a; q < b; ++q) {
          const double dx = nearest(0, sx_[q] - xi), dy = nearest(1, sy_[q] - f.y[i]);
          const double r = std::hypot(dx, dy);
          if (r >= reach) continue;
          const double w = kernel_.w(r);
          s[2 * q] += w * (p + f.rho[i] * (gx * dx + gy * dy));  // Adami 2012 (27), a_w = 0
          s[2 * q + 1] += w;
        }
      }
    }
  }
  return s;
}

std::vector<double> Probes::readings(const std::vector<double>& sums) const {
  std::vector<double> out;
  for (std::size_t k = 0; k + 1 < first_.size(); ++k) {
    double total = 0;
    for (std::size_t q = first_[k]; q < first_[k + 1]; ++q)
      if (sums[2 * q + 1] > 0) total += sums[2 * q] / sums[2 * q + 1];  // dry points read 0
    out.push_back(total / static_cast<double>(first_[k + 1] - first_[k]));
  }
  return out;
}

}  // namespace crownsph
