#include "crownsph/analysis/state_diff.hpp"

#include <cmath>
#include <filesystem>
#include <optional>

#include "crownsph/error.hpp"
#include "crownsph/io/hdf5.hpp"

namespace crownsph {

StateDiff diff_frames(const Frame& a, const Frame& b, double d0, double U, double rho0,
                      double period_x, double period_y) {
  auto nearest = [](double d, double period) {
    return period > 0 ? d - period * std::round(d / period) : d;
  };
  if (a.size() != b.size() || a.id != b.id || a.kind != b.kind)
    throw SystemError("the two frames do not hold the same particles (" + std::to_string(a.size()) +
                      " vs " + std::to_string(b.size()) + ")");
  StateDiff d;
  d.time_a = a.time;
  d.time_b = b.time;
  double sp = 0, sv = 0, sr = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.kind[i] != 0) continue;
    ++d.fluid;
    const double ep =
        std::hypot(nearest(a.x[i] - b.x[i], period_x), nearest(a.y[i] - b.y[i], period_y)) / d0;
    const double ev = std::hypot(a.u[i] - b.u[i], a.v[i] - b.v[i]) / U;
    const double er = std::abs(a.rho[i] - b.rho[i]) / rho0;
    sp += ep * ep;
    sv += ev * ev;
    sr += er * er;
    d.position.max = std::max(d.position.max, ep);
    d.velocity.max = std::max(d.velocity.max, ev);
    d.density.max = std::max(d.density.max, er);
    d.peak_pressure_a = std::max(d.peak_pressure_a, a.p[i]);
    d.peak_pressure_b = std::max(d.peak_pressure_b, b.p[i]);
  }
  const double n = d.fluid > 0 ? static_cast<double>(d.fluid) : 1.0;
  d.position.rms = std::sqrt(sp / n);
  d.velocity.rms = std::sqrt(sv / n);
  d.density.rms = std::sqrt(sr / n);
  return d;
}

std::size_t frame_near(const std::string& dir, double t) {
  const std::size_t n = count_frames(dir);
  if (n == 0) throw SystemError(dir + ": no complete frame");
  if (t < 0) return n - 1;
  std::size_t best = 0;
  double gap = INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    const double g = std::abs(frame_time(dir, k) - t);
    if (g < gap) gap = g, best = k;
  }
  return best;
}

namespace {
// The attribute, or nothing where the run's particles.h5 has none; `path` names the file read.
std::optional<double> find_attribute(const std::string& dir, const std::string& name,
                                     std::string& path) {
  path = std::filesystem::is_directory(dir) ? dir + "/particles.h5" : dir;
  h5::Handle f = h5::open_file(path, false);
  if (H5Aexists(f.get(), name.c_str()) <= 0) return {};
  return h5::read_attr_double(f.get(), name);
}
}  // namespace

double run_attribute(const std::string& dir, const std::string& name, double fallback) {
  std::string path;
  return find_attribute(dir, name, path).value_or(fallback);
}

double run_attribute(const std::string& dir, const std::string& name) {
  std::string path;
  if (const auto v = find_attribute(dir, name, path)) return *v;
  throw SystemError(path + ": no attribute '" + name + "'");
}

}  // namespace crownsph
