#include <stdexcept>

#include "crownsph/error.hpp"
#include "crownsph/integrators/arkode_erk.hpp"
#include "crownsph/integrators/cvode_adams.hpp"
#include "crownsph/integrators/predictor_corrector.hpp"
#include "crownsph/simulation.hpp"

namespace crownsph {

void check_integrator_choice(const Scene& s) {
  const auto& in = s.integrator;
  if (in.method != "arkode-erk") return;
  try {
    erk_table(in.table);
  } catch (const std::invalid_argument& e) {
    s.fail("integrator.table", e.what());
  }
}

std::unique_ptr<Integrator> make_integrator(const Scene& s, OdeProblem problem, const double* y0,
                                            const StartPoint& start) {
  const auto& in = s.integrator;
  check_integrator_choice(s);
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
    const bool hook_edits = s.physics.mls && !(s.physics.mls_interval > 0);
    o.reset_mode = in.mls_mode == "reset" || !hook_edits;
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
