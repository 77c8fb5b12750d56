#include "crownsph/integrators/sundials.hpp"

#include <omp.h>

#include "crownsph/error.hpp"

namespace crownsph::sun {

Context::Context() {
  if (SUNContext_Create(nullptr, &ctx_) != 0) throw SystemError("SUNContext_Create failed");
}

Vector::Vector(std::size_t n, const Context& ctx) : n_(n) {
  const int threads = omp_get_max_threads();
  const auto len = static_cast<sunindextype>(n);
  v_ = threads > 1 ? N_VNew_OpenMP(len, threads, ctx.get()) : N_VNew_Serial(len, ctx.get());
  if (!v_) throw SystemError("cannot allocate an N_Vector of " + std::to_string(n));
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
