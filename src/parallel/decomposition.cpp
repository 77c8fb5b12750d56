#include "crownsph/parallel/decomposition.hpp"

#include <algorithm>
#include <limits>

namespace crownsph {

double Decomposition::imbalance() const {
  if (fluid_counts.empty() || nf_global == 0) return 1.0;
  const long most = *std::max_element(fluid_counts.begin(), fluid_counts.end());
  return static_cast<double>(most) * static_cast<double>(fluid_counts.size()) /
         static_cast<double>(nf_global);
}

namespace {

// The slab of x: the number of interior edges at or below it.
std::size_t slab_of(const Decomposition& d, double x) {
  const auto first = d.edges.begin() + 1, last = d.edges.end() - 1;
  return static_cast<std::size_t>(std::upper_bound(first, last, x) - first);
}

}  // namespace

bool Decomposition::every_slab_holds_fluid() const {
  return std::find(fluid_counts.begin(), fluid_counts.end(), 0) == fluid_counts.end();
}

Decomposition decompose(const Layout& L, const double* y, const Communicator& comm) {
  const std::size_t nf = L.fluid.size(), np = static_cast<std::size_t>(comm.size());
  constexpr double inf = std::numeric_limits<double>::infinity();
  Decomposition d;
  d.nf_global = nf;
  std::vector<double> x(nf);
  for (std::size_t i = 0; i < nf; ++i) x[i] = L.ghosts.wrap(0, y[i]);
  std::vector<double> sorted = x;
  std::sort(sorted.begin(), sorted.end());
  d.edges.assign(np + 1, inf);
  d.edges[0] = -inf;
  for (std::size_t r = 1; r < np; ++r) d.edges[r] = nf ? sorted[r * nf / np] : 0.0;
  auto owner = [&d](double xv) { return slab_of(d, xv); };
  const auto me = static_cast<std::size_t>(comm.rank());
  d.fluid_counts.assign(np, 0);
  for (std::size_t i = 0; i < nf; ++i) {
    const std::size_t r = owner(x[i]);
    ++d.fluid_counts[r];
    if (r == me) d.fluid.push_back(i);
  }
  const WallSet& W = L.walls;
  for (std::size_t k = 0; k < W.size(); ++k) {
    const auto foot = static_cast<std::size_t>(W.foot[k]);  // an R-particle's foot is itself
    if (owner(L.ghosts.wrap(0, W.x[foot])) == me) d.walls.push_back(k);
  }
  return d;
}

Layout local_layout(const Layout& G, const Decomposition& d, const double* y) {
  Layout L = G;
  const std::size_t nf = G.fluid.size();
  FluidSet& f = L.fluid;
  for (auto* v : {&f.x, &f.y, &f.u, &f.v, &f.rho}) v->clear();
  for (std::size_t i : d.fluid) {
    f.x.push_back(y[i]);
    f.y.push_back(y[nf + i]);
    f.u.push_back(y[2 * nf + i]);
    f.v.push_back(y[3 * nf + i]);
    f.rho.push_back(y[4 * nf + i]);
  }
  L.global_fluid = d.fluid;
  L.global_walls = d.walls;
  L.global_particles = G.fluid.size() + G.walls.size();
  const WallSet& GW = G.walls;
  WallSet& W = L.walls;
  W = WallSet{};
  W.mass = GW.mass;
  std::vector<int> local_index(GW.size(), -1);
  for (std::size_t k = 0; k < d.walls.size(); ++k) local_index[d.walls[k]] = static_cast<int>(k);
  for (std::size_t g : d.walls) {
    W.x.push_back(GW.x[g]);
    W.y.push_back(GW.y[g]);
    W.kind.push_back(GW.kind[g]);
    W.foot.push_back(local_index[static_cast<std::size_t>(GW.foot[g])]);
    W.probe_x.push_back(GW.probe_x[g]);
    W.probe_y.push_back(GW.probe_y[g]);
    W.ratio.push_back(GW.ratio[g]);
    W.u.push_back(GW.u[g]);
    W.v.push_back(GW.v[g]);
  }
  return L;
}

std::vector<double> local_part(const double* y, const Decomposition& d) {
  const std::size_t n = d.fluid.size(), nf = d.nf_global;
  std::vector<double> out(5 * n);
  for (std::size_t c = 0; c < 5; ++c)
    for (std::size_t k = 0; k < n; ++k) out[c * n + k] = y[c * nf + d.fluid[k]];
  return out;
}

std::vector<double> gather_state(const double* y, const Decomposition& d,
                                 const Communicator& comm) {
  const std::size_t n = d.fluid.size(), nf = d.nf_global;
  std::vector<std::int64_t> ids(d.fluid.begin(), d.fluid.end());
  const std::vector<std::int64_t> all_ids = comm.gather(ids);
  std::vector<double> out(comm.root() ? 5 * nf : 0);
  for (std::size_t c = 0; c < 5; ++c) {
    const std::vector<double> part(y + c * n, y + (c + 1) * n);
    const std::vector<double> all = comm.gather(part);  // in the order of all_ids
    for (std::size_t k = 0; k < all.size(); ++k)
      out[c * nf + static_cast<std::size_t>(all_ids[k])] = all[k];
  }
  return out;
}

double slab_imbalance(const double* y, const Decomposition& d, const GhostSpec& g,
                      const Communicator& comm) {
  std::vector<long> counts(static_cast<std::size_t>(comm.size()), 0);
  for (std::size_t k = 0; k < d.fluid.size(); ++k) ++counts[slab_of(d, g.wrap(0, y[k]))];
  comm.sum(counts);
  const long most = *std::max_element(counts.begin(), counts.end());
  return d.nf_global ? static_cast<double>(most) * static_cast<double>(counts.size()) /
                           static_cast<double>(d.nf_global)
                     : 1.0;
}

double slab_overshoot(const double* y, const Decomposition& d, const GhostSpec& g,
                      const Communicator& comm) {
  const auto r = static_cast<std::size_t>(comm.rank());
  const double lo = d.edges[r], hi = d.edges[r + 1];
  double worst = 0;
  for (std::size_t k = 0; k < d.fluid.size(); ++k) {
    const double x = g.wrap(0, y[k]);
    worst = std::max({worst, lo - x, x - hi});
  }
  return worst;
}

}  // namespace crownsph
