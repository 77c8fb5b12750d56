#pragma once
// The spectrum of the semidiscretisation's Jacobian J = df/dy at a state, and the largest step
// an explicit method's stability function allows for it (docs/integrators.md, "Stability
// predicted"). J is never formed: Arnoldi (Spectra's implicitly restarted GenEigsSolver) works
// on Jacobian-vector products, central finite differences of f.
#include <complex>
#include <functional>
#include <vector>

namespace crownsph {

using Rhs = std::function<void(const double* y, double* ydot)>;

struct Spectrum {
  std::vector<std::complex<double>> eigenvalues;  // [1/s], largest magnitude first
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
// for small systems and to check the Arnoldi estimate.
Spectrum dense_jacobian_spectrum(const Rhs& f, const std::vector<double>& y,
                                 const std::vector<double>& scale);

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
