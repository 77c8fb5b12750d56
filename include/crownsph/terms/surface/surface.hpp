#pragma once
// What the surface-tension forms share (src/terms/surface/): the smoothed colour a^, its gradient
// n (MODEL.md (7)), the surface deltas, their calibrations on a flat lattice face, the capillary
// step bound, and one maker per form (physics.surface_form, surface_tension.cpp).
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <vector>

#include "crownsph/kernel/kernel.hpp"
#include "crownsph/model/particles.hpp"
#include "crownsph/terms/term.hpp"

namespace crownsph::surface {

// What measures a band particle's part of its surface: |n| (the stress form's and csf's) or the
// colour's deficiency (the pair tension's, colour_deficiency).
enum class Measure { Gradient, Deficiency };

// (1 - a / a_bulk)^1.5 of a particle of colour a, 0 below 0.01 (the bulk's disorder).
double colour_deficiency(double a, double inv_a_bulk);
// The colour of the flat square lattice's bulk (d0 = 1, V = 1). k: the kernel in units of d0.
double lattice_bulk_colour(const Kernel& k);
// The integral of |n| across a flat free surface's band (d0 = 1): 0.23 at h/d0 = 1.5, where a
// two-phase interface would give 1. `threshold`: zeta h, a particle has a normal where |n| > zeta.
double flat_surface_band_integral(const Kernel& k, double threshold);
// The interface delta (interface_delta) of each row of a flat lattice face, top row first, with
// C = 1, and the C that makes the momentum equation (8) carry sigma across a cut normal to it.
std::vector<double> interface_delta_rows(const Kernel& k, double threshold, Measure m);
double interface_delta_constant(const std::vector<double>& rows, const Kernel& k);

// The per-evaluation passes over the fluid particles (walls keep a = 1, no normal).
// a_i = sum_j V_j W_ij; where `close` is given, close[i] says whether i has a neighbour nearer than
// the distance where W = 1 / inv_w_close.
void colour(const ParticleArrays& P, const NeighbourList& nl, double* a,
            std::vector<std::uint8_t>* close = nullptr, double inv_w_close = 0.0);

// n_i = sum_j V_j (a^_j - a^_i) grad W_ij, handed to visit(i, nx, ny, |n|) (|n| > 0).
template <class Visit>
void each_normal(const ParticleArrays& P, const NeighbourList& nl, const double* a, Visit&& visit) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < P.nf; ++i) {
    double nx = 0, ny = 0;
    const double ai = a[i], xi = P.x[i], yi = P.y[i];
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      const double s = P.vol[j] * (a[j] - ai);
      nx += s * (nl.f[q] * (xi - P.x[j]));
      ny += s * (nl.f[q] * (yi - P.y[j]));
    }
    visit(i, nx, ny, std::hypot(nx, ny));
  }
}

// The stored normals of the csf and pair forms: n^ and scale |n| where |n| > zeta, else 0.
struct Normals {
  ParticleArrays::FieldId x, y, magnitude;
  explicit Normals(ParticleArrays& P);
  // Computes them from the colour and refreshes their ghosts.
  void compute(TermContext& c, const double* a, double zeta, double scale) const;
};

// delta_i = C m_i / J_i, J_i = sum_j V_j m_j w_line(t_ij) over the neighbours that face i's way
// (t_ij along the surface), m = |n| or the deficiency: it integrates to C across every face, thin
// sheets' too. Needs the ghosts' normals and measure.
void interface_delta(const ParticleArrays& P, const NeighbourList& nl, const Normals& n,
                     const double* measure, double C, const Kernel& line, double* delta);

// MODEL.md's capillary bound dt <= k sqrt(rho0 h^3 / (2 pi sigma)) (k = capillary_coeff), times
// a form's own factor (docs/integrators.md, "The capillary bound").
inline double capillary_bound(const ModelParams& mp, const IntegratorSpec& ig, double factor) {
  const double h = mp.h;
  return factor * ig.capillary_coeff *
         std::sqrt(mp.rho0 * h * h * h / (2.0 * std::numbers::pi * mp.sigma));
}

// The scene's kernel in units of d0, for the lattice calibrations.
inline Kernel lattice_kernel(const Scene& s) {
  return Kernel(s.h_over_d0, s.kernel);
}

// The forms: the stress (7) as MODEL.md writes it, Morris' curvature force, the pair tension.
std::unique_ptr<Term> make_paper_stress(ParticleArrays& P);
std::unique_ptr<Term> make_csf(const Scene& s, ParticleArrays& P);
std::unique_ptr<Term> make_pair_tension(const Scene& s, ParticleArrays& P);

}  // namespace crownsph::surface
