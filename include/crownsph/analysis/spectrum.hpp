#pragma once
// The spectrum of the semidiscretisation's Jacobian J = df/dy at a state, and the largest step
// an explicit method's stability function allows for it (docs/integrators.md, "Stability
// predicted"). J is never formed: Arnoldi (Spectra's implicitly restarted GenEigsSolver) works
// on Jacobian-vector products, central finite differences of f.
#include <complex>
#include <cstddef>
#include <functional>
#include <vector>

namespace crownsph {

using Rhs = std::function<void(const double* y, double* ydot)>;

// A mode that grows (Re lambda > 0): its eigenvalue and where its amplitude lies, |v_k|^2 of its
// eigenvector in the scaled variables, summing to 1.
struct GrowingMode {
  std::complex<double> lambda;  // [1/s]
  std::vector<double> weight;   // per unknown
};

struct Spectrum {
  std::vector<std::complex<double>> eigenvalues;  // [1/s], largest magnitude first
  std::vector<GrowingMode> growing;               // dense_jacobian_spectrum only, fastest first
  long evaluations = 0;                           // of f
  bool converged = false;
};

// The nev eigenvalues of largest magnitude of df/dy at y, by Arnoldi with ncv > nev + 1 Krylov
// vectors. `scale`: each component's typical size (OdeProblem::scale); the products are taken
// in the scaled variables y/scale (a similarity: the eigenvalues are unchanged), with a relative
// perturbation of 1e-6.
// most_damped: the nev eigenvalues of smallest (most negative) real part instead, the other end
// of the spectrum's hull, where a method's region must reach along the real axis.
Spectrum jacobian_spectrum(const Rhs& f, const std::vector<double>& y,
                           const std::vector<double>& scale, int nev, int ncv,
                           bool most_damped = false);

// Every eigenvalue of df/dy at y, from the dense Jacobian (one central difference per column):
// for small systems and to check the Arnoldi estimate. With growing_modes, also the eigenvectors
// of the modes with Re lambda > kGrowingFloor times the spectral radius (below it a real part is
// the finite differences' error: docs/integrators.md, "Growing modes").
constexpr double kGrowingFloor = 1e-6;
Spectrum dense_jacobian_spectrum(const Rhs& f, const std::vector<double>& y,
                                 const std::vector<double>& scale, bool growing_modes = false);

// The participation number of a mode over particles: (sum w_i)^2 / sum w_i^2 for the particles'
// shares w_i of its weight (the unknowns of particle i being i, i + n, ..., i + (blocks - 1) n):
// 1 for a mode on one particle, n for one spread evenly.
double participation(const std::vector<double>& weight, std::size_t blocks);

// The largest step dt with |R(dt lambda)| <= 1 for every eigenvalue lambda, given R's
// polynomial coefficients (erk_tables.hpp). An eigenvalue with Re lambda > 0 grows at any
// step: it counts as if it were on the imaginary axis at the same |Im lambda| (its growth
// rate is the model's, which no step size removes). Eigenvalues at 0 impose nothing.
double largest_stable_step(const std::vector<double>& gamma,
                           const std::vector<std::complex<double>>& eigenvalues);

// The same over a finite horizon: the largest dt (found by scanning upward from 0 in 40000 steps
// up to min(40/max|lambda|, horizon), then bisecting) below which no mode grows by more than
// `growth` in `horizon` seconds, i.e. (horizon/dt) ln|R(dt lambda)| <= ln(growth) for every lambda.
// A run that fails only when a mode has grown from its start amplitude to the solution's size obeys
// this rather than |R| <= 1 (docs/integrators.md, "Stability predicted").
double largest_stable_step(const std::vector<double>& gamma,
                           const std::vector<std::complex<double>>& eigenvalues, double horizon,
                           double growth);

}  // namespace crownsph
