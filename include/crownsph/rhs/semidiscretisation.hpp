#pragma once
// The SPH semidiscretisation of a scene as an ODE y' = f(y) for the integrators (MODEL.md
// section 2): the state's size and typical scales, f, and the explicit step bound of section 4.
// The one place that makes it: the run, the tests and the benchmarks take it from here and add
// their own step hooks.
#include "crownsph/integrators/integrator.hpp"
#include "crownsph/layout/layout.hpp"
#include "crownsph/rhs/rhs.hpp"
#include "crownsph/scene/scene.hpp"

namespace crownsph {

// `f` must outlive the problem. Scales (absolute tolerances are rtol * atol_scale * scale):
// d0 for positions, the scene's reference speed U for velocities (1 m/s where it has none),
// rho0 for densities.
OdeProblem semidiscretisation(const Scene& scene, const Layout& layout, RightHandSide& f);

}  // namespace crownsph
