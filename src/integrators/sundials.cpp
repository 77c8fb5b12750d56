#include "crownsph/integrators/sundials.hpp"

#include <cmath>

#include "crownsph/error.hpp"

#ifdef CROWNSPH_HAVE_MPI
#include <mpi.h>
#include <nvector/nvector_mpiplusx.h>
#endif

namespace crownsph::sun {

namespace {

// The WRMS norm sqrt(sum (x_i w_i)^2 / N) of ARKODE's and CVODE's error tests, summed so that
// the result depends only on the values, not on their order or on how they are split over
// processes (pre-rounded summation, as in Demmel & Nguyen's reproducible sums): each term is cut
// into a part on the grid of ulp(s1), s1 a power of two above 2 N max, and a rest on a finer
// grid; the parts add exactly, within a process and across processes, in any order. Two levels
// leave an error of about N^3 max 2^-104. One process and many then take the same steps.
double reproducible_wrms(N_Vector x, N_Vector w) {
  N_Vector xl = x, wl = w;
  void* comm = N_VGetCommunicator(x);
#ifdef CROWNSPH_HAVE_MPI
  if (N_VGetVectorID(x) == SUNDIALS_NVEC_MPIPLUSX) {
    xl = N_VGetLocalVector_MPIPlusX(x);
    wl = N_VGetLocalVector_MPIPlusX(w);
  }
#endif
  const double* xd = N_VGetArrayPointer(xl);
  const double* wd = N_VGetArrayPointer(wl);
  const auto n = static_cast<std::size_t>(N_VGetLength(xl));
  const double count = static_cast<double>(N_VGetLength(x));  // over every process
  double most = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = xd[i] * wd[i], a = t * t;
    most = a > most || a != a ? a : most;  // NaN wins
  }
#ifdef CROWNSPH_HAVE_MPI
  MPI_Comm* mc = static_cast<MPI_Comm*>(comm);
  if (mc) MPI_Allreduce(MPI_IN_PLACE, &most, 1, MPI_DOUBLE, MPI_MAX, *mc);
#else
  (void)comm;
#endif
  if (!(most > 0) || !std::isfinite(most)) return most == 0 ? 0.0 : std::sqrt(most);
  const double s1 = std::ldexp(1.0, std::ilogb(2.0 * count * most) + 1);
  const double u1 = std::ldexp(s1, -52);  // the grid of the first level
  const double s2 = std::ldexp(1.0, std::ilogb(count * u1) + 2);
  double sums[2] = {0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) {
    const double t = xd[i] * wd[i], a = t * t;
    const double q1 = (s1 + a) - s1, r = a - q1, q2 = (s2 + r) - s2;
    sums[0] += q1;  // exact: multiples of u1, below s1 in sum
    sums[1] += q2;
  }
#ifdef CROWNSPH_HAVE_MPI
  if (mc) MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, *mc);
#endif
  return std::sqrt((sums[0] + sums[1]) / count);
}

}  // namespace

Context::Context() {
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw SystemError("SUNContext_Create failed");
}

Vector::Vector(std::size_t n, const Context& ctx, const Communicator& comm) : n_(n) {
  v_ = N_VNew_Serial(static_cast<sunindextype>(n), ctx.get());
  if (!v_) throw SystemError("cannot allocate an N_Vector of " + std::to_string(n));
#ifdef CROWNSPH_HAVE_MPI
  if (!comm.alone()) {
    local_ = v_;
    v_ = N_VMake_MPIPlusX(*static_cast<MPI_Comm*>(comm.handle()), local_, ctx.get());
    if (!v_) throw SystemError("N_VMake_MPIPlusX failed");
  }
#else
  (void)comm;
#endif
  v_->ops->nvwrmsnorm = reproducible_wrms;  // clones copy the operations
}

void check(int flag, const char* call, char* (*flag_name)(long int)) {
  if (flag >= 0) return;
  const char* name = flag_name ? flag_name(flag) : nullptr;
  std::string msg = std::string(call) + " failed with " + (name ? name : "flag") + " (" +
                    std::to_string(flag) + ")";
  // SUNDIALS allocates the name with malloc.
  if (name) free(const_cast<char*>(name));
  throw RunError(msg);
}

}  // namespace crownsph::sun
