// The colour, normals and surface deltas that the surface-tension forms share (surface.hpp), and
// their calibrations on the flat square lattice (d0 = 1; rows y = 0, -1, ... top row first).
#include "crownsph/terms/surface/surface.hpp"

#include <cmath>

#include "crownsph/ghosts/ghosts.hpp"

namespace crownsph::surface {

double colour_deficiency(double a, double inv_a_bulk) {
  // 0.01: the lattice's second row (0.028 at h/d0 = 1.5) passes it, the bulk's disorder does not.
  const double d = 1.0 - a * inv_a_bulk;
  return d > 0.01 ? std::pow(d, 1.5) : 0.0;
}

double lattice_bulk_colour(const Kernel& k) {
  const int w = static_cast<int>(std::ceil(k.support())) + 1;
  double a = 0;
  for (int j = -w; j <= w; ++j)
    for (int i = -w; i <= w; ++i) a += k.w(std::hypot(i, j));
  return a;
}

namespace {

// The measure of the central column's particle in each row of a flat free surface, 0 where |n| <=
// zeta (the band). Deep and wide enough that the rows below the band see a full support.
std::vector<double> flat_surface_band(const Kernel& k, double threshold, Measure measure) {
  const double h_over_d0 = k.h();
  const int w = 12, depth = static_cast<int>(4 * h_over_d0) + 8;
  auto colour_at = [&](double x, double y) {
    double a = 0;
    for (int j = 0; j >= -depth; --j)
      for (int i = -w; i <= w; ++i) a += k.w(std::hypot(x - i, y - j));
    return a;
  };
  const double zeta = threshold / h_over_d0;  // in units of 1/d0
  const double inv_bulk = 1.0 / lattice_bulk_colour(k);
  std::vector<double> band;
  for (int j = 0; j >= -depth + static_cast<int>(2 * h_over_d0) + 2; --j) {
    const double ai = colour_at(0, j);
    double ny = 0;
    for (int jj = 0; jj >= -depth; --jj)
      for (int i = -w; i <= w; ++i) {
        const double r = std::hypot(0.0 - i, j - jj);
        ny += (colour_at(i, jj) - ai) * k.f(r) * (j - jj);
      }
    const double m = measure == Measure::Gradient ? std::abs(ny) : colour_deficiency(ai, inv_bulk);
    band.push_back(std::abs(ny) > zeta ? m : 0.0);
  }
  return band;
}

}  // namespace

double flat_surface_band_integral(const Kernel& k, double threshold) {
  double integral = 0;
  for (double n : flat_surface_band(k, threshold, Measure::Gradient)) integral += n;
  return integral;
}

std::vector<double> interface_delta_rows(const Kernel& k, double threshold, Measure measure) {
  const std::vector<double> band = flat_surface_band(k, threshold, measure);
  const int rows = static_cast<int>(band.size()), w = static_cast<int>(std::ceil(2 * k.h()));
  std::vector<double> delta(band.size(), 0.0);
  for (int row = 0; row < rows; ++row) {
    if (band[row] == 0.0) continue;
    double J = 0;
    for (int b = -w; b <= w; ++b)
      for (int a = -w; a <= w; ++a) {
        const int other = row + b;  // rows below the top one; none above it
        if (other >= 0 && other < rows && std::hypot(a, b) < k.support())
          J += band[other] * k.w_line(a);
      }
    delta[row] = band[row] / J;
  }
  return delta;
}

double interface_delta_constant(const std::vector<double>& delta, const Kernel& k) {
  const int rows = static_cast<int>(delta.size()), w = static_cast<int>(std::ceil(2 * k.h()));
  // The cut between columns 0 and 1: i in columns >= 1, j in columns <= 0, phi_xx = delta, the
  // tension sum_ij V_i V_j (phi_i + phi_j) . grad W_ij of (8) across it.
  double tension = 0;
  for (int ri = 0; ri < rows; ++ri)
    for (int rj = 0; rj < rows; ++rj)
      for (int ci = 1; ci <= w; ++ci)
        for (int cj = ci - w; cj <= 0; ++cj) {
          const double dx = ci - cj, r = std::hypot(dx, ri - rj);
          tension -= (delta[ri] + delta[rj]) * k.f(r) * dx;
        }
  return 1.0 / tension;
}

void colour(const ParticleArrays& P, const NeighbourList& nl, double* a,
            std::vector<std::uint8_t>* close, double inv_w_close) {
  // The close marks come with the colour's sums: a second pass over every list cost 30 of the 517
  // ns per particle and evaluation of the pair tension on paper_case2.
  if (close) close->resize(P.nf);
  std::uint8_t* mark = close ? close->data() : nullptr;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < P.nf; ++i) {
    double s = 0;
    unsigned n_close = 0;  // i itself among them (W(0) > W(d0))
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      s += P.vol[nl.j[q]] * nl.w[q];
      if (mark) n_close += nl.w[q] * inv_w_close > 1.0;
    }
    a[i] = s;
    if (mark) mark[i] = n_close > 1;
  }
  for (std::size_t i = P.nf; i < P.nf + P.nw; ++i) a[i] = 1.0;
}

Normals::Normals(ParticleArrays& P)
    : x(P.add_field("normal_x")),
      y(P.add_field("normal_y")),
      magnitude(P.add_field("normal_magnitude")) {}

void Normals::compute(TermContext& c, const double* a, double zeta, double scale) const {
  ParticleArrays& P = c.P;
  double* nx = P.field(x).data();
  double* ny = P.field(y).data();
  double* nm = P.field(magnitude).data();
  each_normal(P, c.nl, a, [&](std::size_t i, double vx, double vy, double n) {
    const bool ok = n > zeta;
    nx[i] = ok ? vx / n : 0.0;
    ny[i] = ok ? vy / n : 0.0;
    nm[i] = ok ? scale * n : 0.0;
  });
  c.ghosts.refresh(P, {{&P.field(x), Parity::Odd},
                       {&P.field(y), Parity::Even},
                       {&P.field(magnitude), Parity::Even}});
}

void interface_delta(const ParticleArrays& P, const NeighbourList& nl, const Normals& n,
                     const double* measure, double C, const Kernel& line, double* delta) {
  const double* nx = P.field(n.x).data();
  const double* ny = P.field(n.y).data();
  const double* nmag = P.field(n.magnitude).data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < P.nf; ++i) {
    if (nmag[i] == 0.0) {
      delta[i] = 0.0;
      continue;
    }
    double J = 0;  // > 0: i itself faces its own way
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      if (!(nx[i] * nx[j] + ny[i] * ny[j] > 0)) continue;
      const double t = (P.x[j] - P.x[i]) * ny[i] - (P.y[j] - P.y[i]) * nx[i];  // along the face
      J += P.vol[j] * measure[j] * line.w_line(t);
    }
    const double m = measure[i];
    delta[i] = m > 0 ? C * m / J : 0.0;  // J >= V_i m_i w_line(0) > 0
  }
}

}  // namespace crownsph::surface
