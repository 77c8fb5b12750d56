#pragma once
// Explicit Runge-Kutta tables by name: ARKODE's built-in ones and crownsph's own (the RDPK3Sp
// methods of Ranocha et al. 2022, made for wave-dominated spectra), each table's stability
// function R(z), and the ARKODE handle that ERKStep steps with.
// clang-format off
#include <cstdio>  // first: arkode_butcher.h uses FILE without including <stdio.h>
#include <arkode/arkode_butcher.h>
// clang-format on

#include <complex>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace crownsph {

struct ErkTable {
  std::string name;    // as integrator.table takes it, without ARKODE's "ARKODE_" prefix
  std::string source;  // "ARKODE 6.4" or the reference
  int stages = 0, order = 0, embedded_order = 0;  // embedded_order 0: no error estimate
  std::vector<double> A;                          // stages x stages, row-major, strictly lower
  std::vector<double> b, c, d;                    // weights, nodes, embedded weights (or empty)
  double a(int i, int j) const { return A[static_cast<std::size_t>(i * stages + j)]; }
  // First same as last: the last stage is f(y_{n+1}) (last row of A equal to b, last node 1).
  bool fsal() const;
};

// Every name integrator.table accepts: ARKODE 6.4's explicit tables, then crownsph's own.
std::vector<std::string> erk_table_names();

// The table of that name ("DORMAND_PRINCE_7_4_5", "ARKODE_DORMAND_PRINCE_7_4_5",
// "RDPK3SpFSAL49"); throws std::invalid_argument listing the known names for any other.
ErkTable erk_table(const std::string& name);

// The predictor-corrector of MODEL.md section 4 as a Runge-Kutta table: the explicit midpoint
// rule (y_{n+1} = y_n + dt f(t + dt/2, y_n + dt/2 f_n)). For stability analysis only.
ErkTable pc_table();

// R(z) = sum_k gamma_k z^k for y' = lambda y, z = dt lambda: gamma_0 = 1, gamma_k = b A^(k-1) 1.
std::vector<double> stability_polynomial(const ErkTable& t);
std::complex<double> stability_function(const std::vector<double>& gamma, std::complex<double> z);

// The largest r such that |R(r' e^(i theta))| <= 1 (to 1e-12) for every r' <= r, for a ray in
// the closed left half-plane (cos theta <= 0): scanned outward to r_max in steps of r_max/20000,
// then bisected. A right-half-plane eigenvalue grows whatever the step; callers put it on the
// imaginary axis (docs/integrators.md, "Stability predicted").
double stability_radius(const std::vector<double>& gamma, double theta, double r_max = 40.0);

// The largest x in [0, upper] such that ok holds at every point of a scan of n steps up to x:
// the first failing step of the scan, refined by bisection to rounding. Returns upper if the
// scan never fails. (Stability boundaries: a region need not be star-shaped, so a bisection
// from the start alone could jump over a gap.)
double last_good_before_failure(const std::function<bool(double)>& ok, double upper, int n);

struct ButcherTableDeleter {
  void operator()(ARKodeButcherTableMem* B) const { ARKodeButcherTable_Free(B); }
};
using ButcherTable = std::unique_ptr<ARKodeButcherTableMem, ButcherTableDeleter>;
// An ARKODE table holding t's coefficients (ARKodeButcherTable_Create).
ButcherTable make_butcher_table(const ErkTable& t);

}  // namespace crownsph
