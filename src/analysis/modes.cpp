// What `crownsph spectrum` reports beside the eigenvalues (docs/integrators.md, "Stability
// predicted" and "Growing modes"): each method's largest stable Courant number, and the growing
// modes' spread and share in the surface layer.
#include "crownsph/analysis/modes.hpp"

#include <algorithm>
#include <cmath>

#include "crownsph/box.hpp"
#include "crownsph/integrators/erk_tables.hpp"
#include "crownsph/neighbours/neighbours.hpp"

namespace crownsph {

// pc and every ERK table: the largest stable C = dt c / h for the eigenvalues.
std::vector<Prediction> predictions(const std::vector<std::complex<double>>& ev, double c, double h,
                                    double horizon, double growth) {
  std::vector<Prediction> out;
  const auto add = [&](const ErkTable& t, const std::string& name) {
    const auto gamma = stability_polynomial(t);
    const double dt = largest_stable_step(gamma, ev);
    const double dt_h = horizon > 0 ? largest_stable_step(gamma, ev, horizon, growth) : NAN;
    out.push_back({name, t.stages - (t.fsal() ? 1 : 0), dt * c / h, dt_h * c / h, gamma});
  };
  add(pc_table(), "pc");
  for (const auto& name : erk_table_names()) add(erk_table(name), name);
  return out;
}

namespace {

// Each fluid particle's Shepard sum sum_j (m / rho_j) W_ij over the fluid (self included) at
// state y, from the neighbour search over the particles' bounding box.
std::vector<double> shepard_sums(const double* y, std::size_t nf, double mass, const Kernel& k) {
  const double *x = y, *yy = y + nf, *rho = y + 4 * nf;
  const auto [x0, x1] = std::minmax_element(x, x + nf);
  const auto [y0, y1] = std::minmax_element(yy, yy + nf);
  CellList cells;
  cells.build(x, yy, nf, Box{*x0, *x1, *y0, *y1}, k.support());
  NeighbourList nl;
  build_neighbours(cells, k, x, yy, nf, nl);
  std::vector<double> a(nf, 0.0);
  for (std::size_t i = 0; i < nf; ++i)
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) a[i] += mass / rho[nl.j[q]] * nl.w[q];
  return a;
}

}  // namespace

// The surface layer: the particles whose Shepard sum falls short of the median's by more than 1 %,
// the outer two rows of a lattice at h/d0 = 1.5 (0.73 and 0.975 of the bulk's). Walls do not
// count, so beside a wall the layer takes in the fluid's rows there too.
std::vector<ModeSummary> summarise(const std::vector<GrowingMode>& modes, const double* y,
                                   std::size_t nf, double mass, const Kernel& kernel) {
  if (modes.empty()) return {};  // the sums are O(nf^2)
  std::vector<double> a = shepard_sums(y, nf, mass, kernel), sorted = a;
  std::nth_element(sorted.begin(), sorted.begin() + nf / 2, sorted.end());
  const double cut = 0.99 * sorted[nf / 2];
  std::vector<ModeSummary> out;
  for (const auto& m : modes) {
    const std::size_t blocks = m.weight.size() / nf;  // the state's unknowns per particle
    double surface = 0;
    for (std::size_t i = 0; i < nf; ++i)
      if (a[i] < cut)
        for (std::size_t b = 0; b < blocks; ++b) surface += m.weight[b * nf + i];
    out.push_back({m.lambda, participation(m.weight, blocks), surface});
  }
  return out;
}

}  // namespace crownsph
