#pragma once
// The integrator that the scene's [integrator] settings name, made from those settings alone: it
// knows nothing of SPH (docs/architecture.md, "The integrator seam").
#include <memory>

#include "crownsph/integrators/integrator.hpp"
#include "crownsph/scene/scene.hpp"

namespace crownsph {

// `hook_edits_state`: the problem's step hook may change the state (MLS every K steps), so ERK
// must pass each step's end through a post-processing function rather than reuse its last stage.
std::unique_ptr<Integrator> make_integrator(const IntegratorSpec& spec, OdeProblem problem,
                                            const double* y0, const StartPoint& start,
                                            bool hook_edits_state);

}  // namespace crownsph
