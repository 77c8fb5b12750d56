#include "crownsph/rhs/semidiscretisation.hpp"

namespace crownsph {

OdeProblem semidiscretisation(const Scene& s, const Layout& L, RightHandSide& f) {
  OdeProblem pb;
  pb.size = f.state_size();
  pb.comm = f.comm();
  pb.rhs = [&f](double t, const double* y, double* yd) { f.evaluate(t, y, yd); };
  const IntegratorSpec ig = s.integrator;
  pb.cfl = ig.cfl;
  pb.stable_dt = [&f, ig] { return f.bounds(ig).min(); };
  const std::size_t n = L.fluid.size();
  const double U = s.derived.U > 0 ? s.derived.U : 1.0;
  pb.scale.resize(pb.size);
  for (std::size_t k = 0; k < pb.size; ++k)
    pb.scale[k] = k < 2 * n ? L.d0 : k < 4 * n ? U : s.fluid.rho0;
  return pb;
}

}  // namespace crownsph
