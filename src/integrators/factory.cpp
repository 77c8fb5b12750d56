#include "crownsph/error.hpp"
#include "crownsph/integrators/predictor_corrector.hpp"
#include "crownsph/simulation.hpp"

namespace crownsph {

std::unique_ptr<Integrator> make_integrator(const Scene& s, OdeProblem problem, const double* y0, double t0) {
  const auto& in = s.integrator;
  if (in.method == "pc") return std::make_unique<PredictorCorrector>(std::move(problem), y0, t0, in.dt);
  // arkode-erk and cvode-adams are accepted by the scene reader but not built yet.
  throw InputError(s.file, 0, "integrator.method",
                   "'" + in.method + "' is not available in this build yet; use \"pc\"");
}

}  // namespace crownsph
