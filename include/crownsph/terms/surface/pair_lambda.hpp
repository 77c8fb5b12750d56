#pragma once
// The pair tension's renormalisation (physics.surface_form = "pairwise",
// src/terms/surface/pair_tension.cpp), a pure function so that tests can pin its limits down.
#include <algorithm>

namespace crownsph {

// lambda_i = a_i / tau_i kept within [lo, hi]: a_i is band particle i's share of the surface plus
// its core's virial over k, tau_i the Kirkwood-Buff tension its pairs carry per unit weight. Where
// tau_i <= 0 (the pairs facing its way lie mostly across the surface) no lambda carries a_i: then
// hi if a_i > 0 and lo if not, the limits of a_i / tau_i as tau_i falls to 0 from above, so that
// lambda_i stays continuous where tau_i crosses 0. The form first shipped took a_i / tau_i itself
// where both were negative: 9.7e5 when tau_i passed just below 0 (paper_case1_st at 6.62 ms), and
// the pairs kicked nine particles by up to 42 m/s in one step (docs/validation.md section 10,
// "Unbounded lambda").
inline double pair_lambda_clipped(double a, double tau, double lo, double hi) {
  if (!(tau > 0)) return a > 0 ? hi : lo;
  return tau * hi > a ? std::max(lo, a / tau) : hi;  // as first shipped where tau_i > 0
}

}  // namespace crownsph
