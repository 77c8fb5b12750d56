// Surface tension (MODEL.md (7), Morris 2000): smoothed colour, normals, and either the surface
// stress phi = sigma |n| (I - n^ n^) in the momentum equation (8) ("stress", the model as
// written), Morris' curvature force sigma kappa n ("csf"), or a central pair tension between the
// particles of the surface band ("pairwise", which conserves momentum and holds on thin sheets).
// Keys: physics.surface_tension (on/off), surface_form, surface_delta ("none", "flat" or the
// per-interface "interface"), normal_threshold, curvature_smoothing, bulk_core. Step bound:
// capillary (MODEL.md section 4).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <vector>

#include "crownsph/ghosts/ghosts.hpp"
#include "crownsph/terms/pair_tension.hpp"
#include "crownsph/terms/term.hpp"

namespace crownsph {

// What measures each band particle's part of its surface (physics.pair_share): |n_i|, the colour
// gradient (the interface delta as first built, and the stress form's), or the colour's own
// deficiency (1 - a^_i / a^_bulk)^kDeficiencyPower, which falls off within two rows of a free
// surface where |n| spreads over three, so that the tension sits nearer the liquid's edge
// (pair_calibration's Tolman length: 0.56 d0 against 1.28 at h/d0 = 1.5).
enum class SurfaceMeasure { Gradient, Deficiency };
constexpr double kDeficiencyPower = 1.5;

// The deficiency measure of a particle whose colour is a, the bulk's a_bulk; 0 (the particle is
// in the bulk, under the bulk core) below kDeficiencyFloor, which the lattice's second row (0.028
// at h/d0 = 1.5) passes and the bulk's disorder (under 0.01) does not. Without it the third and
// fourth rows, in the band by |n| with a share near 0, had neither core and the square drop at
// L/40 broke at 14 ms from there.
constexpr double kDeficiencyFloor = 0.01;
double colour_deficiency(double a, double inv_a_bulk) {
  const double d = 1.0 - a * inv_a_bulk;
  return d > kDeficiencyFloor ? std::pow(d, kDeficiencyPower) : 0.0;
}

// The colour of the flat lattice's bulk (d0 = 1, V = 1): the deficiency's reference.
double lattice_bulk_colour(const Kernel& k) {
  const int w = static_cast<int>(std::ceil(k.support())) + 1;
  double a = 0;
  for (int j = -w; j <= w; ++j)
    for (int i = -w; i <= w; ++i) a += k.w(std::hypot(i, j));
  return a;
}

// The measure (|n| or the deficiency) of the central column's particle in each row of a flat free
// surface of the square lattice (d0 = 1; rows y = 0, -1, -2, ..., top row first), 0 where |n| <=
// zeta = normal_threshold / h: the surface band. Deep and wide enough that the rows below the band
// see a full support. Same sums as the passes.
// k: the kernel in units of d0 (its h is h/d0).
std::vector<double> flat_surface_band(const Kernel& k, double normal_threshold,
                                      SurfaceMeasure measure = SurfaceMeasure::Gradient) {
  const double h_over_d0 = k.h();
  const int w = 12, depth = static_cast<int>(4 * h_over_d0) + 8;
  auto colour = [&](double x, double y) {
    double a = 0;
    for (int j = 0; j >= -depth; --j)
      for (int i = -w; i <= w; ++i) a += k.w(std::hypot(x - i, y - j));
    return a;
  };
  const double zeta = normal_threshold / h_over_d0;  // in units of 1/d0
  const double inv_bulk = 1.0 / lattice_bulk_colour(k);
  std::vector<double> band;
  for (int j = 0; j >= -depth + static_cast<int>(2 * h_over_d0) + 2; --j) {
    const double ai = colour(0, j);
    double ny = 0;
    for (int jj = 0; jj >= -depth; --jj)
      for (int i = -w; i <= w; ++i) {
        const double r = std::hypot(0.0 - i, j - jj);
        ny += (colour(i, jj) - ai) * k.f(r) * (j - jj);
      }
    const double m =
        measure == SurfaceMeasure::Gradient ? std::abs(ny) : colour_deficiency(ai, inv_bulk);
    band.push_back(std::abs(ny) > zeta ? m : 0.0);
  }
  return band;
}

// The integral of |n| across the band (times d0 = 1): the fraction of the unit jump that the
// smoothed colour of a free surface captures. About 0.23 at h/d0 = 1.5 (a two-phase interface
// would give 1).
double flat_surface_band_integral(const Kernel& k, double normal_threshold) {
  double integral = 0;
  for (double n : flat_surface_band(k, normal_threshold)) integral += n;
  return integral;
}

// surface_delta = "interface": delta_i = C |n_i| / J_i, where J_i = sum_j V_j |n_j| w(t_ij) over
// the neighbours whose normals face the same way (n^_i . n^_j > 0), t_ij being their distance
// along the surface (normal to n^_i) and w the kernel on the line (Kernel::w_line): J_i
// estimates the integral of |n| across i's own face, whatever the magnitude or the width of its
// band (a sheet thinner than the kernel's support has a smaller colour jump on each face, spread
// over fewer rows), so that delta integrates to C across every face. C is set on the flat lattice
// surface so that the tension the discrete momentum equation (8) transmits across a cut normal to
// it, the sum over pairs astride the cut of V_i V_j (phi_i + phi_j) . grad W_ij, is sigma.

// The interface delta of each row of the flat lattice surface of flat_surface_band, with C = 1.
std::vector<double> interface_delta_rows(const Kernel& k, double normal_threshold,
                                         SurfaceMeasure measure = SurfaceMeasure::Gradient) {
  const double h_over_d0 = k.h();
  const std::vector<double> band = flat_surface_band(k, normal_threshold, measure);
  const int rows = static_cast<int>(band.size()), w = static_cast<int>(std::ceil(2 * h_over_d0));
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

// C for the rows of interface_delta_rows.
double interface_delta_constant(const std::vector<double>& delta, const Kernel& k) {
  const double h_over_d0 = k.h();
  const int rows = static_cast<int>(delta.size()), w = static_cast<int>(std::ceil(2 * h_over_d0));
  // The cut between columns 0 and 1: i in columns >= 1, j in columns <= 0, phi_xx = delta.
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

double interface_delta_constant(const Kernel& k, double normal_threshold,
                                SurfaceMeasure measure = SurfaceMeasure::Gradient) {
  return interface_delta_constant(interface_delta_rows(k, normal_threshold, measure), k);
}

// surface_form = "pairwise" (docs/model.md): a central force between every two particles of a
// surface band whose normals face the same way, F_ij = sigma k (lambda_i + lambda_j)/2 w_ij r^_ij
// (attraction), plus a repulsive core below d0. Central and antisymmetric, it conserves linear
// and angular momentum; a protruding particle is pulled back towards its neighbours, as a string
// under tension pulls in where it bends. lambda_i = a_i / tau_i renormalises each particle's pairs
// so that it carries the tension sigma over its share a_i of the surface, whatever the arrangement
// of its neighbours (tau_i: the Kirkwood-Buff tension its pairs carry per unit weight); without it
// the tension depended on the lattice's orientation, and a lattice disc held 1.3 sigma/R. It is
// kept within [kLambdaLow, kLambdaHigh] times a flat face's, so that a corner or a lone particle,
// whose tau is small, is not given an outsized pull. The core's virial kappa_i counts too: where
// pairs are pressed closer than d0 (a disordered band, after the square drop's start) the core
// pushes them apart along the surface and takes tension away, which lambda_i = (a_i + kappa_i / k)
// / tau_i gives back (without it the square drop held 0.91 sigma/R at L/40, with it 1.00; a core 3x
// as strong, 0.78: docs/validation.md). On the lattice at rest the core is idle: kappa = 0.
constexpr double kLambdaLow = 0.5, kLambdaHigh = 1.5;
// The Tolman correction 1 - delta kappa_i is kept within 1 -+ kTolmanClip: the drops it is for
// have R >= 5 delta; a particle standing out (kappa ~ 1/d0) keeps 3/4 of its pull back.
constexpr double kTolmanClip = 0.25;
// The core: sigma kCore (a_i a_j)^(2/3) (d0/h)^2 ((W_ij/W(d0))^4 - 1) where W_ij > W(d0), as
// Monaghan's artificial stress grows; without it pairs of band particles close to nothing within
// 1 ms on a disc at rest.
constexpr double kCore = 1.0;
// The bulk core (physics.bulk_core = epsilon): epsilon sigma core_profile between two
// fluid particles closer than d0 of which neither is in the band. The pressure gradient alone
// cannot part a pair pressed together: the spline's gradient vanishes at r = 0, and at h/d0 = 1.5
// the lattice neighbour sits on its inflection, so two particles that the start-up pushes closer
// than d0 stay paired, and the pairs spread (the square drop at L/40 without it: 784 of 1600 by
// 100 ms, nearest neighbours at 0.00 d0). The core is idle on the lattice (W_ij <= W(d0)). It is
// scaled by sigma, as the capillary forces that press the pairs together: scaled by rho0 c^2 d0
// (epsilon = 1e-3) it held the square as well but was 0.62 sigma on the Taylor-Culick sheet (c =
// 30 m/s) and 14 sigma in the crown, and slowed the rim of a 10-row sheet to 0.71 of
// Taylor-Culick's speed. The band keeps the surface's own core, whose virial the renormalisation
// counts: with the bulk core also between band particles the drop turned elastic (0.85 sigma/R),
// and also between the band and the bulk it bore part of the surface's pull on the coarse disc
// (0.74 sigma/R at R/d0 = 11; docs/validation.md section 10). physics.band_bulk_core = r_bb / d0
// puts it between the band and the bulk where closer than r_bb (the deficiency share's default
// 0.95): with the gradient share, 0.9 brought the square at L/80 to rest and broke the disc at R/d0
// = 45, 0.95 took 5 % off the square at L/40, so its default stays 0 (docs/validation.md section
// 10). The profile of both cores: (W_ij/W(d0))^4 - 1 when W_ij > W(d0) (closer than d0), else 0;
// w_ratio = W_ij / W(d0).
double core_profile(double w_ratio) {
  const double f2 = w_ratio * w_ratio, f4 = f2 * f2;
  return f4 > 1 ? f4 - 1 : 0.0;
}

// The surface core's repulsion of a pair of band particles in units of sigma: kCore bb (d0/h)^2
// core_profile.
double pair_core(double bb, double w_ratio, double d0_over_h) {
  return kCore * bb * core_profile(w_ratio) * d0_over_h * d0_over_h;
}

// surface_form = "pairwise": the attraction of a pair of band particles, in units of sigma:
// bb t^4 g(q) (d0/h)^2, bb = (a_i a_j)^(2/3) with a = V delta / d0 (each one's share of the
// surface, in d0), t^2 = 1 - (m^.r^)^2 its tangentiality about the pair's mean normal m^, and g(q)
// = q^3 (2 - q), q = r/h, which grows up to q = 1.5 so that the first and second neighbours along a
// surface (q = 2/3, 4/3) hold each other apart rather than clump.
double pair_attraction(double bb, double t2, double q, double d0_over_h) {
  return bb * t2 * t2 * q * q * q * (2 - q) * d0_over_h * d0_over_h;
}

// The pair's share of the surface's Kirkwood-Buff tension (tangential minus normal virial), in
// units of sigma d0, per unit weight: r (2 t^2 - 1) / 2.
double pair_virial(double r_over_d0, double t2) {
  return 0.5 * r_over_d0 * (2 * t2 - 1);
}

// The least-squares solution of A x = b (more rows than columns), from the normal equations by
// Gaussian elimination with partial pivoting: a 10-unknown system, once at start-up (plain loops:
// Eigen's dense solvers draw GCC 12's false "maybe uninitialized" AVX-512 warning, CMakeLists.txt).
std::vector<double> least_squares(const std::vector<std::vector<double>>& A,
                                  const std::vector<double>& b) {
  const std::size_t m = A.size(), n = A.front().size();
  std::vector<std::vector<double>> N(n, std::vector<double>(n + 1, 0.0));  // [A^T A | A^T b]
  for (std::size_t r = 0; r < m; ++r)
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) N[i][j] += A[r][i] * A[r][j];
      N[i][n] += A[r][i] * b[r];
    }
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r)
      if (std::abs(N[r][c]) > std::abs(N[pivot][c])) pivot = r;
    std::swap(N[c], N[pivot]);
    for (std::size_t r = c + 1; r < n; ++r) {
      const double f = N[r][c] / N[c][c];
      for (std::size_t j = c; j <= n; ++j) N[r][j] -= f * N[c][j];
    }
  }
  std::vector<double> x(n, 0.0);
  for (std::size_t c = n; c-- > 0;) {
    double s = N[c][n];
    for (std::size_t j = c + 1; j < n; ++j) s -= N[c][j] * x[j];
    x[c] = s / N[c][c];
  }
  return x;
}

// On the flat lattice surface (d0 = 1, sigma = 1, rows r = 0, 1, ... from the face down, row r at
// depth r + 1/2 below the equimolar surface): lambda_flat, the face's mean a / tau (tau_i = sum_j
// w_ij virial_ij, the renormalisation below); k, which makes the face carry sigma once every pair
// is weighed by (lambda_i + lambda_j) / 2, two ways (physics.pair_calibration); and the depth of
// the surface of tension below the face (its Tolman length, in d0).
//
// The pressure: the pairs pull the band's rows together across the face as well as along it, and
// at rest the band's pressures balance that, row by row. In a continuum the pressure would then
// take exactly the pairs' normal virial off their tangential one (the Kirkwood-Buff tension). The
// discrete pressure force of (8) transmits more along the face than that near a free surface,
// whose particles lack the neighbours above them: calibrated on the Kirkwood-Buff tension alone, a
// face carried 0.933 sigma (a free sheet at rest, measured, 0.94; the square drop at L/80, 0.956
// sigma/R). k_virial is that (the default, "virial"); for k_pressure ("pressure") the band's
// pressures are solved for, and the pairs and those pressures together transmit sigma across a
// cut normal to the face.
//
// The Tolman length delta: the tension sits in rows 1/2 to 5/2 d0 deep, so that on a drop of
// radius R (the equimolar one, of the liquid's area) it acts on rows of radius R - z, and the
// inside pressure is sigma/R (1 + delta/R): +5.7 % at R/d0 = 22.6 and +2.8 % at 45, with delta =
// 1.28 d0 at h/d0 = 1.5 (the pairs' and the pressures' shares, weighed by depth). That and the
// pressure's 0.933 made the square drop's 0.998 sigma/R at L/40 a cancellation, and 0.956 at L/80.
// physics.tolman_correction weighs each band particle by 1 - delta kappa_i to take it out (in
// pair_lambda): with k_pressure the square holds 1.008 and 0.986, but discs that start on the
// lattice break, so both are off by default (docs/validation.md section 10).
struct PairCalibration {
  double k_virial;    // k of the Kirkwood-Buff tension (physics.pair_calibration = "virial")
  double k_pressure;  // k with the band's pressures ("pressure")
  double lambda_flat, tolman;
};
PairCalibration pair_calibration(const Kernel& kernel, double normal_threshold,
                                 SurfaceMeasure measure) {
  const double h_over_d0 = kernel.h();
  const std::vector<double> a = interface_delta_rows(kernel, normal_threshold, measure);
  const double C = interface_delta_constant(a, kernel);
  const int band = static_cast<int>(a.size()), w = static_cast<int>(std::ceil(2 * h_over_d0));
  std::vector<double> tau(a.size(), 0.0), lambda(a.size(), 0.0);
  // visit(ri, rj, c, r, w_ij) for the band's pairs, w_ij the attraction per unit lambda.
  auto each_pair = [&](auto&& visit) {
    for (int ri = 0; ri < band; ++ri)
      for (int rj = 0; rj < band; ++rj)
        for (int c = -w; c <= w; ++c) {
          const double r = std::hypot(c, ri - rj), q = r / h_over_d0;
          if (a[ri] == 0.0 || a[rj] == 0.0 || r == 0.0 || !(q < 2.0)) continue;
          visit(ri, rj, c, r,
                pair_attraction(std::cbrt(C * a[ri] * C * a[rj] * C * a[ri] * C * a[rj]),
                                c * c / (r * r), q, 1.0 / h_over_d0));
        }
  };
  each_pair([&](int ri, int, int c, double r, double wa) {
    tau[ri] += wa * pair_virial(r, c * c / (r * r));
  });
  double sa = 0, st = 0;
  for (int r = 0; r < band; ++r) {
    if (a[r] == 0.0) continue;
    lambda[r] = C * a[r] / tau[r];
    sa += C * a[r];
    st += tau[r];
  }
  // The pairs' pull towards the face on each row, and the pressures p_r (in sigma / d0, zero below
  // the top `unknown` rows) that balance it: the force of (8) on a row-r particle is -sum_j (p_r +
  // p_s) F(r_ij) (y_i - y_j), with V = d0^2. Least squares over rows deeper than the unknowns,
  // where the pressures' alternating tail (a factor of 3 a row) has died out.
  const int rows = band + 6, unknown = band;
  // visit(ri, rj, c, r) for every pair of the lattice's top `rows` rows within the support.
  auto each_lattice_pair = [&](auto&& visit) {
    for (int ri = 0; ri < rows; ++ri)
      for (int rj = 0; rj < rows; ++rj)
        for (int c = -w; c <= w; ++c) {
          const double r = std::hypot(c, ri - rj);
          if (r != 0.0 && r < kernel.support()) visit(ri, rj, c, r);
        }
  };
  std::vector<std::vector<double>> A(rows, std::vector<double>(unknown, 0.0));
  std::vector<double> minus_pull(rows, 0.0);
  each_pair([&](int ri, int rj, int, double r, double wa) {
    minus_pull[ri] -= 0.5 * (lambda[ri] + lambda[rj]) * wa * (ri - rj) / r;
  });
  each_lattice_pair([&](int ri, int rj, int, double r) {
    const double g = -kernel.f(r) * (rj - ri);
    if (ri < unknown) A[ri][ri] += g;
    if (rj < unknown) A[ri][rj] += g;
  });
  const std::vector<double> p = least_squares(A, minus_pull);
  auto pressure = [&](int r) { return r < unknown ? p[r] : 0.0; };
  // Across the cut between columns 0 and 1: a pair c columns apart straddles it c times. Each
  // pair's share goes half to each of its rows, for the depth of the surface of tension.
  std::vector<double> share(static_cast<std::size_t>(rows), 0.0);
  each_pair([&](int ri, int rj, int c, double r, double wa) {
    if (c <= 0) return;
    const double t = 0.5 * (lambda[ri] + lambda[rj]) * wa * c * c / r;
    share[ri] += 0.5 * t;
    share[rj] += 0.5 * t;
  });
  each_lattice_pair([&](int ri, int rj, int c, double r) {
    if (c <= 0) return;
    const double t = (pressure(ri) + pressure(rj)) * kernel.f(r) * c * c;
    share[ri] += 0.5 * t;
    share[rj] += 0.5 * t;
  });
  double T = 0, moment = 0;
  for (int r = 0; r < rows; ++r) {
    T += share[r];
    moment += share[r] * (r + 0.5);
  }
  // The Kirkwood-Buff tension per unit length. By the pairs' symmetry it is sum_r lambda_r tau_r =
  // sa up to rounding; summed over the pairs as before the options, so that the default's k
  // stays bitwise e3e2de6's.
  double T_virial = 0;
  each_pair([&](int ri, int rj, int c, double r, double wa) {
    T_virial += 0.5 * (lambda[ri] + lambda[rj]) * (wa * pair_virial(r, c * c / (r * r)));
  });
  return {1.0 / T_virial, 1.0 / T, sa / st, moment / T};
}

// The pairwise form's stiffest mode, where capillarity dominates the spectrum (sigma x 1e4 and x
// 1e5 on a disc at rest, crownsph spectrum), is |lambda| = 3.85 sqrt(sigma / (rho h^3)), nearly
// undamped: pc keeps its growth over 10 ms under 1e4 up to |lambda| dt = 0.35 and 0.24. MODEL.md's
// bound at the default k = 0.25 allows |lambda| dt = 0.38; times kPairStep, 0.19. It binds only
// where sigma / h nears rho c^2: the acoustic bound at cfl = 0.3 is smaller by (0.125 / 0.3)
// sqrt(rho c^2 h / (2 pi sigma)), 3.4 on laplace_disc, 24 on paper_case2 (docs/integrators.md,
// "The capillary bound").
constexpr double kPairStep = 0.5;
// pair_share = "deficiency", whose tension sits in the outer row: its stiffest mode is 4.95
// sqrt(sigma / (rho h^3)) on the same disc (4.20 at d0 = 200 um, against 3.07), 1.285 times the
// gradient share's, so its bound is smaller by as much: |lambda| dt = 0.19 again.
constexpr double kPairStepDeficiency = 0.39;

// The pairwise form's default normal_threshold (zeta h), as the csf square drop's (read below).
constexpr double kPairThreshold = 0.03;
constexpr double kDeficiencyBandBulk = 0.95;  // r_bb / d0 of the deficiency share (read below)

namespace {

// The scene's kernel in units of d0, for the lattice calibrations above.
Kernel lattice_kernel(const Scene& s) {
  return Kernel(s.h_over_d0, s.kernel);
}

// 1 / W(r d0) [m^2] of the scene's kernel: where a core starts, r in d0.
double inverse_w_at(const Scene& s, double r) {
  return 1.0 / Kernel(s.derived.h, s.kernel).w(r * s.d0);
}

enum class Form { Stress, Csf, Pairwise };  // (7), Morris' curvature force, the pair tension

struct Settings : TermSettings {
  bool on = true;
  Form form = Form::Stress;
  std::string delta;        // "none" | "flat" | "interface" (docs/model.md)
  double threshold = 0.01;  // zeta h: a particle has a normal where |n| > zeta (MODEL.md: 0.01)
  int smoothing = 0;        // csf: Shepard passes over the curvature
  double bulk_core = 0.25;  // pairwise: epsilon of the bulk core (bulk_core above), 0 for none
  double band_bulk = 0.0;   // pairwise: r_bb / d0, the bulk core between band and bulk within r_bb
  bool pressure_k = false;  // pairwise: k with the band's pressures (pair_calibration)
  bool tolman = false;      // pairwise: the Tolman correction (pair_calibration, pair_lambda)
  SurfaceMeasure share = SurfaceMeasure::Gradient;  // physics.pair_share (pairwise only)
};

class SurfaceTension final : public Term {
 public:
  SurfaceTension(const Settings& s, const Scene& scene, ParticleArrays& P)
      : s_(s),
        interface_(s.delta == "interface"),
        stored_(s.form == Form::Csf || interface_),
        scale_(s.delta == "flat"
                   ? 1.0 / flat_surface_band_integral(lattice_kernel(scene), s.threshold)
                   : 1.0),
        delta_lattice_(interface_
                           ? interface_delta_constant(lattice_kernel(scene), s.threshold, s.share)
                           : 0.0),
        pairs_(s.form == Form::Pairwise
                   ? pair_calibration(lattice_kernel(scene), s.threshold, s.share)
                   : PairCalibration{}),
        inv_bulk_colour_(1.0 / lattice_bulk_colour(lattice_kernel(scene))),
        inv_w0_(inverse_w_at(scene, 1.0)),
        inv_wbb_(s.band_bulk > 0 ? inverse_w_at(scene, s.band_bulk) : 0.0),
        colour_(P.add_field("colour")) {
    if (!stored_) return;
    nx_ = P.add_field("normal_x");
    ny_ = P.add_field("normal_y");
    nmag_ = P.add_field("normal_magnitude");
    if (interface_) delta_ = P.add_field("surface_delta");
    if (s.form == Form::Pairwise) {
      share_ = P.add_field("surface_share");
      lambda_ = P.add_field("surface_lambda");
    }
    if (s.form != Form::Csf) return;
    kappa_ = P.add_field("curvature");
    kappa_prev_ = P.add_field("curvature_before_smoothing");
  }

  double pair_k() const { return s_.pressure_k ? pairs_.k_pressure : pairs_.k_virial; }

  TermNeeds needs() const override {
    return {.fluid_lists = true, .stress = s_.form == Form::Stress};
  }

  void fields(TermContext& c) override {
    colour(c);
    c.ghosts.refresh(c.P, {{&c.P.field(colour_), Parity::Even}});
    normals(c);
    if (!stored_) return;  // the stress went into S, whose ghosts the right-hand side refreshes
    c.ghosts.refresh(c.P, {{&c.P.field(nx_), Parity::Odd},
                           {&c.P.field(ny_), Parity::Even},
                           {&c.P.field(nmag_), Parity::Even}});
    if (interface_) interface_delta(c);
    if (s_.form == Form::Pairwise) {
      pair_shares(c);
      c.ghosts.refresh(c.P,
                       {{&c.P.field(delta_), Parity::Even}, {&c.P.field(share_), Parity::Even}});
      pair_lambda(c);
      return c.ghosts.refresh(c.P, {{&c.P.field(lambda_), Parity::Even}});
    }
    if (s_.form == Form::Stress) return add_stress(c);
    curvature(c);
    for (int k = 0; k < s_.smoothing; ++k) {
      c.ghosts.refresh(c.P, {{&c.P.field(kappa_), Parity::Even}});
      smooth_curvature(c);
    }
  }

  // csf: a_i += sigma kappa_i n_i / rho_i, per particle.
  void rates(TermContext& c, double* ydot) override {
    if (s_.form == Form::Pairwise) return pair_rates(c, ydot);
    if (s_.form != Form::Csf) return;
    const ParticleArrays& P = c.P;
    const std::size_t nf = P.nf;
    const double* nx = P.field(nx_).data();
    const double* ny = P.field(ny_).data();
    const double* delta = P.field(interface_ ? delta_ : nmag_).data();
    const double* kappa = P.field(kappa_).data();
    const double sigma = c.mp.sigma;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      const double k = sigma * kappa[i] * delta[i] / P.rho[i];
      ydot[2 * nf + i] += k * nx[i];
      ydot[3 * nf + i] += k * ny[i];
    }
  }

  // MODEL.md's capillary bound dt <= k sqrt(rho0 h^3 / (2 pi sigma)), k = capillary_coeff; the
  // pairwise form's times kPairStep (docs/integrators.md, "The capillary bound").
  double step_bound(const ModelParams& mp, const IntegratorSpec& ig) const override {
    const double h = mp.h;
    const double k = s_.form != Form::Pairwise                ? 1.0
                     : s_.share == SurfaceMeasure::Deficiency ? kPairStepDeficiency
                                                              : kPairStep;
    return k * ig.capillary_coeff *
           std::sqrt(mp.rho0 * h * h * h / (2.0 * std::numbers::pi * mp.sigma));
  }

 private:
  // Smoothed colour a^_i = sum_j V_j W_ij for fluid particles; walls keep a = 1 (they are never
  // a free surface). With the bulk core, the same pass marks the particles that have a neighbour
  // closer than d0 (W_ij > W(d0), i itself aside), so that bulk_force reads the lists of those few
  // only: a second pass over every bulk particle's list cost 30 of the 517 ns per particle and
  // evaluation on paper_case2 (docs/validation.md section 10, the cost).
  void colour(TermContext& c) {
    ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    double* a = P.field(colour_).data();
    const bool mark = s_.form == Form::Pairwise && s_.bulk_core > 0;
    if (mark) close_.resize(P.nf);  // every entry written below
    const double inv_w0 = inv_w0_;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nf; ++i) {
      double s = 0;
      unsigned n_close = 0;  // i itself among them (W(0) > W(d0))
      for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
        s += P.vol[nl.j[q]] * nl.w[q];
        if (mark) n_close += nl.w[q] * inv_w0 > 1.0;
      }
      a[i] = s;
      if (mark) close_[i] = n_close > 1;
    }
    for (std::size_t i = P.nf; i < P.nf + P.nw; ++i) a[i] = 1.0;
  }

  // Normals n_i = sum_j V_j (a^_j - a^_i) grad W_ij; then the surface stress phi_i (7) added to
  // S, or (csf, surface_delta = "interface") the unit normal and the scaled |n| stored.
  void normals(TermContext& c) const {
    ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const double* a = P.field(colour_).data();
    const double zeta = s_.threshold / c.mp.h, sigma = c.mp.sigma, scale = scale_;
    const bool stored = stored_;
    double* nxo = stored ? P.field(nx_).data() : nullptr;
    double* nyo = stored ? P.field(ny_).data() : nullptr;
    double* nmo = stored ? P.field(nmag_).data() : nullptr;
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
      const double n = std::hypot(nx, ny);
      const bool ok = n > zeta;
      if (stored) {
        nxo[i] = ok ? nx / n : 0.0;
        nyo[i] = ok ? ny / n : 0.0;
        nmo[i] = ok ? scale * n : 0.0;
      } else if (ok) {
        const double ex = nx / n, ey = ny / n, k = sigma * scale * n;  // phi = sigma |n| (I - n^n^)
        P.sxx[i] += k * (1.0 - ex * ex);
        P.sxy[i] += -k * ex * ey;
        P.syy[i] += k * (1.0 - ey * ey);
      }
    }
  }

  // surface_delta = "interface": delta_i = C m_i / J_i (interface_delta_constant), m_i = |n_i| or
  // (physics.pair_share = "deficiency") the colour's deficiency; needs the ghosts' normals and
  // colour.
  void interface_delta(TermContext& c) {
    ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const double* nx = P.field(nx_).data();
    const double* ny = P.field(ny_).data();
    const double* nmag = P.field(nmag_).data();
    double* delta = P.field(delta_).data();
    const double C = delta_lattice_;
    const double* measure = s_.share == SurfaceMeasure::Deficiency ? deficiencies(P) : nmag;
    const Kernel line(c.mp.h, c.mp.kernel);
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
        const double t =
            (P.x[j] - P.x[i]) * ny[i] - (P.y[j] - P.y[i]) * nx[i];  // along the surface
        J += P.vol[j] * measure[j] * line.w_line(t);
      }
      const double m = measure[i];
      delta[i] = m > 0 ? C * m / J : 0.0;  // J >= V_i m_i w_line(0) > 0
    }
  }

  // pair_share = "deficiency": every particle's colour_deficiency (the ghosts' from their
  // refreshed colour; the walls', whose colour is 1, 0), once per evaluation.
  const double* deficiencies(const ParticleArrays& P) {
    const double* colour = P.field(colour_).data();
    deficiency_.resize(P.size());
    const double inv_bulk = inv_bulk_colour_;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.size(); ++i)
      deficiency_[i] = colour_deficiency(colour[i], inv_bulk);
    return deficiency_.data();
  }

  // The surface stress (7) phi_i = sigma delta_i (I - n^_i n^_i) from the stored normals, added to
  // S.
  void add_stress(TermContext& c) const {
    ParticleArrays& P = c.P;
    const double* nx = P.field(nx_).data();
    const double* ny = P.field(ny_).data();
    const double* delta = P.field(interface_ ? delta_ : nmag_).data();
    const double sigma = c.mp.sigma;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nf; ++i) {
      const double k = sigma * delta[i], ex = nx[i], ey = ny[i];
      P.sxx[i] += k * (1.0 - ex * ex);
      P.sxy[i] += -k * ex * ey;
      P.syy[i] += k * (1.0 - ey * ey);
    }
  }

  // pairwise: j is neither i nor a wall, and is in the band (band_pair).
  static bool other_fluid(const ParticleArrays& P, std::size_t i, std::uint32_t j) {
    return j != i && !(j >= P.nf && j < P.nf + P.nw);
  }
  static bool band_pair(const ParticleArrays& P, const double* delta, std::size_t i,
                        std::uint32_t j) {
    return other_fluid(P, i, j) && delta[j] != 0.0;
  }
  // The bulk core's W_ij / W(r0) for the pair (i, j), w = W_ij: r0 = d0 between two bulk
  // particles, r_bb (band_bulk_core) between a band particle and a bulk one, none (0) between two
  // band particles (their surface core, band_core) or with a wall. It pushes where the ratio > 1.
  // r_bb <= d0, so a pair not closer than d0 (w <= W(d0), most of any list) is never pushed: that
  // cheap test comes first.
  double bulk_core_ratio(const ParticleArrays& P, const double* delta, std::size_t i,
                         std::uint32_t j, double w) const {
    if (!(w * inv_w0_ > 1.0) || !other_fluid(P, i, j)) return 0.0;
    const bool band_i = delta[i] != 0.0, band_j = delta[j] != 0.0;
    if (band_i == band_j) return band_i ? 0.0 : w * inv_w0_;
    return w * inv_wbb_;  // 0 without the band-bulk core
  }
  // deficiency: the bulk core's epsilon on every pair of fluid particles (band_core), else 0.
  double core_floor() const {
    return s_.share == SurfaceMeasure::Deficiency ? s_.bulk_core : 0.0;
  }

  // pairwise: each band particle's b_i = a_i^(2/3), a_i = V_i delta_i / d0; needs the ghosts'
  // delta next, with b.
  void pair_shares(TermContext& c) const {
    ParticleArrays& P = c.P;
    const double* delta = P.field(delta_).data();
    double* b = P.field(share_).data();
    const double inv_d0 = 1.0 / c.mp.d0;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nf; ++i) {
      const double a = P.vol[i] * delta[i] * inv_d0;
      b[i] = a != 0.0 ? std::cbrt(a * a) : 0.0;  // the bulk's without a cube root
    }
  }

  // pairwise: tau_i and lambda_i (the renormalisation, pair_calibration), keeping each pair's
  // attraction over r in pair_w_ for pair_rates; 0 for a pair of a band particle that does not
  // attract (a neighbour outside the band, a wall, i itself, or normals that face apart). The
  // bulk particles' entries are left unwritten: band_force reads those of the band only.
  void pair_lambda(TermContext& c) {
    ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const std::size_t nf = P.nf;
    const double* nx = P.field(nx_).data();
    const double* ny = P.field(ny_).data();
    const double* delta = P.field(delta_).data();
    const double* b = P.field(share_).data();
    double* lam = P.field(lambda_).data();
    pair_w_.resize(nl.j.size());
    double* wr = pair_w_.data();
    const double lo = kLambdaLow * pairs_.lambda_flat, hi = kLambdaHigh * pairs_.lambda_flat;
    const double inv_h = 1.0 / c.mp.h, inv_d0 = 1.0 / c.mp.d0, d0h = c.mp.d0 * inv_h;
    const double inv_w0 = inv_w0_, inv_k = 1.0 / pair_k();
    const double tolman = s_.tolman ? pairs_.tolman * c.mp.d0 : 0.0;  // [m]
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      lam[i] = 0.0;
      if (delta[i] == 0.0) continue;
      // The attraction's virial per unit lambda and the core's, both over the pairs that face the
      // same way: across a thin sheet the core pushes the two faces apart, not along them.
      double tau = 0, kappa = 0, curv = 0, weight = 0;
      for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
        const std::uint32_t j = nl.j[q];
        wr[q] = 0.0;
        if (!band_pair(P, delta, i, j)) continue;
        if (!(nx[i] * nx[j] + ny[i] * ny[j] > 0)) continue;
        // Square roots, not std::hypot, which guards against overflow at a price (a tenth of the
        // whole evaluation on paper_case2) where lengths of 1e-6 m and normals of 1 need no guard.
        const double dx = P.x[j] - P.x[i], dy = P.y[j] - P.y[i], r = std::sqrt(dx * dx + dy * dy);
        const double mx = nx[i] + nx[j], my = ny[i] + ny[j];
        const double cn = (mx * dx + my * dy) / (std::sqrt(mx * mx + my * my) * r);
        const double t2 = 1.0 - cn * cn;
        const double w = pair_attraction(b[i] * b[j], t2, r * inv_h, d0h),
                     v = pair_virial(r * inv_d0, t2);
        wr[q] = w / r;
        // The pair's curvature from the normals, which point into the liquid: (n^_i - n^_j).(r_j
        // - r_i) / r^2 = t^2 / rho on a circle, rho the pair's mean radius, whatever its spacing.
        if (tolman > 0) {
          curv += w * ((nx[i] - nx[j]) * dx + (ny[i] - ny[j]) * dy) / (r * r);
          weight += w * t2;
        }
        tau += w * v;
        kappa += band_core(b[i] * b[j], nl.w[q] * inv_w0, d0h) * v;
      }
      const double a = P.vol[i] * delta[i] * inv_d0 + kappa * inv_k;
      lam[i] = pair_lambda_clipped(a, tau, lo, hi);
      // The Tolman correction (pair_calibration), from i's curvature: its pairs' mean, weighed
      // as they pull (a single pair's, at the steps of a lattice disc, kicked it apart). Outside
      // tau, which would give it back.
      if (weight > 0)
        lam[i] *= std::clamp(1.0 - tolman * curv / weight, 1.0 - kTolmanClip, 1.0 + kTolmanClip);
    }
  }

  // pairwise: a_i += sum_j F_ij / m_i: between band particles the attraction (pair_w_) and the
  // surface core, between two particles of the bulk the bulk core (j a fluid particle or its
  // ghost), and between the band and the bulk within band_bulk_core (bulk_core_ratio).
  void pair_rates(TermContext& c, double* ydot) const {
    const ParticleArrays& P = c.P;
    const std::size_t nf = P.nf;
    const double* delta = P.field(delta_).data();
    const double bulk = s_.bulk_core * c.mp.sigma;  // [N/m]
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      Eigen::Vector2d f{0.0, 0.0};
      if (delta[i] != 0.0)
        f = band_force(c, i);
      else if (bulk > 0.0 && close_[i])
        f = bulk_force(c, i, bulk);
      ydot[2 * nf + i] += f.x() / P.m[i];
      ydot[3 * nf + i] += f.y() / P.m[i];
    }
  }

  // pairwise: the surface core of a band pair, at least the bulk core's where core_floor() is set.
  // pair_share = "deficiency" gives the band's second row a share near 0, and so next to no core
  // of its own; with the band's pairs to the bulk also left without one, the square drop at L/40
  // broke at 24 ms and the disc at R/d0 = 23 at 55 ms, from pairs in the second and third rows
  // (nearest neighbours 0.3 d0). With the bulk core on those pairs too (band_force, bulk_force) no
  // pair forms (nearest neighbour 0.84 d0 at 60 ms). docs/validation.md section 10.
  double band_core(double bb, double w_ratio, double d0h) const {
    const double core = pair_core(bb, w_ratio, d0h);
    const double floor = core_floor();
    return floor > 0 ? std::max(core, floor * core_profile(w_ratio)) : core;
  }

  // pairwise: the force on band particle i from the other band particles, and the bulk core's from
  // the bulk within band_bulk_core.
  Eigen::Vector2d band_force(const TermContext& c, std::size_t i) const {
    const ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const double* delta = P.field(delta_).data();
    const double* b = P.field(share_).data();
    const double* lam = P.field(lambda_).data();
    const double* wr = pair_w_.data();
    const double K = 0.5 * pair_k() * c.mp.sigma, d0h = c.mp.d0 / c.mp.h, sigma = c.mp.sigma;
    double fx = 0, fy = 0;
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const std::uint32_t j = nl.j[q];
      if (!band_pair(P, delta, i, j)) {
        const double ratio = bulk_core_ratio(P, delta, i, j, nl.w[q]);
        if (ratio > 1.0) add_core_push(P, i, j, s_.bulk_core * sigma, ratio, fx, fy);  // the bulk's
        continue;
      }
      const double dx = P.x[j] - P.x[i], dy = P.y[j] - P.y[i];
      double f = K * wr[q] * (lam[i] + lam[j]);  // attraction / r
      const double core = band_core(b[i] * b[j], nl.w[q] * inv_w0_, d0h);
      if (core > 0) f -= sigma * core / std::sqrt(dx * dx + dy * dy);  // closer than d0
      fx += f * dx;
      fy += f * dy;
    }
    return {fx, fy};
  }

  // pairwise: the bulk core's force on bulk particle i, bulk = epsilon sigma, from the bulk and,
  // within band_bulk_core, from the band.
  Eigen::Vector2d bulk_force(const TermContext& c, std::size_t i, double bulk) const {
    const ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const double* delta = P.field(delta_).data();
    double fx = 0, fy = 0;
    for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
      const double ratio = bulk_core_ratio(P, delta, i, nl.j[q], nl.w[q]);
      if (ratio > 1.0) add_core_push(P, i, nl.j[q], bulk, ratio, fx, fy);
    }
    return {fx, fy};
  }

  // The bulk core's push on i from j, scale core_profile(ratio) [N/m], ratio = W_ij / W(d0).
  static void add_core_push(const ParticleArrays& P, std::size_t i, std::uint32_t j, double scale,
                            double ratio, double& fx, double& fy) {
    const double dx = P.x[j] - P.x[i], dy = P.y[j] - P.y[i];
    const double f = -scale * core_profile(ratio) / std::sqrt(dx * dx + dy * dy);  // 0 beyond d0
    fx += f * dx;
    fy += f * dy;
  }

  // csf: kappa_i = -sum_j V_j (n^_j - n^_i).grad W_ij / sum_j V_j W_ij over the particles j that
  // have a normal (Morris 2000's correction for the truncated support near the surface).
  void curvature(TermContext& c) const {
    ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    const double* nx = P.field(nx_).data();
    const double* ny = P.field(ny_).data();
    const double* nmag = P.field(nmag_).data();
    double* kappa = P.field(kappa_).data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nf; ++i) {
      if (nmag[i] == 0.0) {
        kappa[i] = 0.0;
        continue;
      }
      double div = 0, norm = 0;
      const double xi = P.x[i], yi = P.y[i];
      for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
        const std::uint32_t j = nl.j[q];
        if (nmag[j] == 0.0) continue;  // walls have none
        const double gx = nl.f[q] * (xi - P.x[j]), gy = nl.f[q] * (yi - P.y[j]);
        div += P.vol[j] * ((nx[j] - nx[i]) * gx + (ny[j] - ny[i]) * gy);
        norm += P.vol[j] * nl.w[q];
      }
      kappa[i] = norm > 0 ? -div / norm : 0.0;
    }
  }

  // csf: one pass of kappa_i <- sum_j V_j W_ij kappa_j / sum_j V_j W_ij over the particles j
  // (self included) that have a normal; needs the ghosts' curvature.
  void smooth_curvature(TermContext& c) const {
    ParticleArrays& P = c.P;
    const NeighbourList& nl = c.nl;
    std::vector<double>& kv = P.field(kappa_);
    std::vector<double>& prev = P.field(kappa_prev_);
    std::copy(kv.begin(), kv.begin() + static_cast<std::ptrdiff_t>(P.size()), prev.begin());
    const double* nmag = P.field(nmag_).data();
    double* kappa = kv.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < P.nf; ++i) {
      if (nmag[i] == 0.0) continue;
      double sk = 0, sw = 0;
      for (std::uint32_t q = nl.first[i]; q < nl.last[i]; ++q) {
        const std::uint32_t j = nl.j[q];
        if (nmag[j] == 0.0) continue;
        const double vw = P.vol[j] * nl.w[q];
        sk += vw * prev[j];
        sw += vw;
      }
      kappa[i] = sk / sw;  // sw > 0: i itself has a normal
    }
  }

  Settings s_;
  bool interface_;        // surface_delta = "interface"
  bool stored_;           // the normals are stored (csf or interface) rather than used at once
  double scale_;          // multiplies |n|: 1, or 1 / (band integral) with surface_delta = "flat"
  double delta_lattice_;  // interface: C of interface_delta_constant
  PairCalibration pairs_{};
  double inv_bulk_colour_;           // 1 / the lattice bulk's colour, for the deficiency
  std::vector<double> deficiency_;   // deficiency: each particle's, by index (deficiencies)
  double inv_w0_;                    // pairwise: 1 / W(d0), where the core starts
  double inv_wbb_;                   // pairwise: 1 / W(r_bb), the band-bulk core's; 0 for none
  std::vector<double> pair_w_;       // pairwise: each pair's attraction over r, by list entry, from
                                     // fields to rates of one evaluation
  std::vector<std::uint8_t> close_;  // bulk core: fluid particle i has a pair closer than d0
  ParticleArrays::FieldId colour_, nx_ = 0, ny_ = 0, nmag_ = 0, delta_ = 0, kappa_ = 0,
                                   kappa_prev_ = 0, share_ = 0, lambda_ = 0;
};

std::shared_ptr<const TermSettings> read(KeyReader& k) {
  auto s = std::make_shared<Settings>();
  s->on = k.boolean("surface_tension", true);
  const std::string form = k.choice("surface_form", "stress", {"stress", "csf", "pairwise"});
  s->form = form == "csf" ? Form::Csf : form == "pairwise" ? Form::Pairwise : Form::Stress;
  const bool pairwise = s->form == Form::Pairwise;
  s->delta =
      k.choice("surface_delta", pairwise ? "interface" : "none", {"none", "flat", "interface"});
  if (pairwise && s->delta != "interface")
    k.fail("surface_delta",
           "physics.surface_form = \"pairwise\" weighs its pairs by the "
           "per-interface delta: must be \"interface\" (or left out)");
  // The pairwise form's default is 0.03: at MODEL.md's 0.01 a particle of the bulk moved by a
  // fraction of d0 gets a normal, and the interface delta gives it a full share of a surface that
  // is not there (the square drop at L/40 kept an rms speed of 1-3 mm/s; at 0.03, 0.5 mm/s).
  s->threshold = k.positive("normal_threshold", pairwise ? kPairThreshold : s->threshold);
  s->smoothing = k.integer("curvature_smoothing", 0);
  if (s->smoothing < 0) k.fail("curvature_smoothing", "must be >= 0");
  s->bulk_core = k.in_range("bulk_core", s->bulk_core, 0.0, 10.0);
  // With --set surface_form over a file's csf scene, its curvature_smoothing is only a warning.
  k.unused("curvature_smoothing", s->form == Form::Csf, "surface_form",
           "physics.surface_form = \"" + form + "\"");
  // The defaults are the combination that meets issue 18's Laplace and Taylor-Culick bounds
  // (docs/validation.md section 10, "The default"): the deficiency share with the pressure
  // calibration and r_bb = 0.95 d0. pair_share = "gradient" alone gives back the earlier default
  // (the virial calibration, no band-bulk core). The other forms' interface delta keeps |n|.
  s->share = k.choice("pair_share", pairwise ? "deficiency" : "gradient",
                      {"gradient", "deficiency"}) == "deficiency"
                 ? SurfaceMeasure::Deficiency
                 : SurfaceMeasure::Gradient;
  const bool deficiency = s->share == SurfaceMeasure::Deficiency;
  s->pressure_k = k.choice("pair_calibration", deficiency ? "pressure" : "virial",
                           {"virial", "pressure"}) == "pressure";
  s->tolman = k.boolean("tolman_correction", s->tolman);
  if (deficiency && !(s->bulk_core > 0))
    k.fail("bulk_core",
           "physics.pair_share = \"deficiency\" needs the bulk core (> 0): it keeps "
           "the band's second row from pairing up (docs/model.md)");
  // The band-bulk core's range in d0: the deficiency share's 0.95 (its second row has next to no
  // surface core of its own; at 1 the square at L/40 read 0.964 sigma/R; 0.9 read as 0.95 within
  // a realisation's spread, and the realisations were run at 0.95), the gradient share's none
  // (docs/validation.md section 10).
  s->band_bulk =
      k.in_range("band_bulk_core", deficiency ? kDeficiencyBandBulk : s->band_bulk, 0.0, 1.0);
  if (s->band_bulk > 0 && !(s->bulk_core > 0))
    k.fail("band_bulk_core", "needs the bulk core (physics.bulk_core > 0), whose epsilon it uses");
  for (const char* key :
       {"bulk_core", "pair_calibration", "tolman_correction", "pair_share", "band_bulk_core"})
    k.unused(key, pairwise, "surface_form", "physics.surface_form = \"" + form + "\"");
  return s;
}

std::pair<std::string, std::string> off(const Scene& scene, const TermSettings& t) {
  const auto& s = static_cast<const Settings&>(t);
  if (!s.on) return {"surface_tension", "physics.surface_tension = false"};
  if (!(scene.fluid.sigma > 0)) return {"surface_tension", "surface tension with fluid.sigma = 0"};
  return {};
}

// pair_share = "deficiency" puts the tension into the outer row, whose own stress, sigma / d0, its
// compression carries: the square drop at L/40 and L/80 broke at its start (a density 10 % off
// next to a corner, 0.1-0.4 ms) at rho0 c^2 d0 / sigma = 17 and 8.6, and held at 24.7 and 34
// (docs/validation.md section 10); the gradient share, over three rows, held at 17. The warning
// is below the least that held, rounded down.
constexpr double kDeficiencyStiffness = 24.0;
std::vector<std::string> warnings(const Scene& scene, const TermSettings& t) {
  const auto& s = static_cast<const Settings&>(t);
  if (s.form != Form::Pairwise || s.share != SurfaceMeasure::Deficiency) return {};
  const FluidProps& f = scene.fluid;
  const double stiffness = f.rho0 * f.c * f.c * scene.d0 / f.sigma;  // sigma > 0: the term is on
  if (stiffness >= kDeficiencyStiffness) return {};
  const Place p = scene.place_of("physics.pair_share");
  char numbers[64];  // the file's name goes outside the fixed buffer, whatever its length
  std::snprintf(numbers, sizeof numbers, "%.3g, under %.0f", stiffness, kDeficiencyStiffness);
  return {"physics.pair_share (" + p.file + ":" + std::to_string(p.line) +
          "): \"deficiency\" with rho0 c^2 d0 / sigma = " + numbers +
          ": its outer row compresses by ~sigma / (rho0 c^2 d0), and the square drop broke at its "
          "start at 17 (docs/validation.md section 10): raise fluid.c"};
}

std::unique_ptr<Term> make(const TermSettings& t, const Scene& scene, ParticleArrays& P) {
  return std::make_unique<SurfaceTension>(static_cast<const Settings&>(t), scene, P);
}

}  // namespace

extern const TermType kSurfaceTensionTerm{
    "surface_tension",
    "capillary",
    read,
    off,
    {"surface_form", "surface_delta", "normal_threshold", "curvature_smoothing", "bulk_core",
     "pair_calibration", "tolman_correction", "pair_share", "band_bulk_core"},
    make,
    warnings};

}  // namespace crownsph
