#include "crownsph/integrators/sundials.hpp"

#include "crownsph/error.hpp"

#ifdef CROWNSPH_HAVE_MPI
#include <mpi.h>
#include <nvector/nvector_mpiplusx.h>
#endif

namespace crownsph::sun {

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
