#include "crownsph/integrators/factory.hpp"

#include "crownsph/integrators/arkode_erk.hpp"
#include "crownsph/integrators/cvode_adams.hpp"
#include "crownsph/integrators/predictor_corrector.hpp"

namespace crownsph {

std::unique_ptr<Integrator> make_integrator(const IntegratorSpec& in, OdeProblem problem,
                                            const double* y0, const StartPoint& start,
                                            bool hook_edits_state) {
  std::unique_ptr<Integrator> out;
  if (in.method == "pc") {
    out = std::make_unique<PredictorCorrector>(std::move(problem), y0, start.t, in.dt);
  } else if (in.method == "arkode-erk") {
    ErkOptions o;
    o.table = in.table;
    o.rtol = in.rtol;
    o.atol_scale = in.atol_scale;
    o.dt_fixed = in.dt;
    o.controller = in.controller;
    o.stability_limit = in.stability_limit;
    // The post-processing function costs an evaluation per step (ARKODE 6.4.1 then evaluates f
    // afresh instead of reusing the FSAL stage): it is set only where a hook edits the state
    // (MLS every K steps in hook mode) or where the table's defect needs it. Otherwise the
    // hooks, which only read the state, run between single steps (ARK_ONE_STEP), as in reset
    // mode, whose restart then never happens.
    o.reset_mode = in.mls_mode == "reset" || !hook_edits_state;
    o.initial_dt = start.dt;
    out = std::make_unique<ArkodeErk>(std::move(problem), y0, start.t, o);
  } else {
    CvodeOptions o;
    o.rtol = in.rtol;
    o.atol_scale = in.atol_scale;
    o.max_order = in.max_order;
    o.initial_dt = start.dt;
    out = std::make_unique<CvodeAdams>(std::move(problem), y0, start.t, o);
  }
  out->continue_count(start.steps);
  return out;
}

}  // namespace crownsph
