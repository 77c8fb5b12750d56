#pragma once
// RAII for SUNDIALS handles, and one place where return codes are checked.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cstddef>
#include <exception>
#include <string>

#include "crownsph/parallel/communicator.hpp"

namespace crownsph::sun {

class Context {
 public:
  Context();
  ~Context() { SUNContext_Free(&ctx_); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  SUNContext get() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

// The state vector, serial: the integrators' vector operations are a few percent of a step
// (docs/performance.md), and serial sums make ARKODE's and CVODE's error norms, and so their
// step sizes, independent of the thread count, which the run changes with the machine's load
// (parallel/thread_governor.hpp). Layout (rhs.hpp): five blocks of nf doubles, x | y | u | v | rho.
// Over several processes it is an MPIPlusX vector over this process's serial part (n its
// length): ARKODE's and CVODE's vector operations then span all of them. Its WRMS norm (the
// error tests') is summed reproducibly, so that it depends on the values only, not on their
// order or their split over processes: any number of processes takes the same steps.
class Vector {
 public:
  Vector(std::size_t n, const Context& ctx, const Communicator& comm = {});
  ~Vector() {
    if (v_) N_VDestroy(v_);
    if (local_) N_VDestroy(local_);
  }
  Vector(const Vector&) = delete;
  Vector& operator=(const Vector&) = delete;
  N_Vector get() const { return v_; }
  double* data() const { return N_VGetArrayPointer(v_); }
  std::size_t size() const { return n_; }

 private:
  N_Vector v_ = nullptr;
  N_Vector local_ = nullptr;  // the serial part of an MPIPlusX vector (it does not own it)
  std::size_t n_;
};

// Throws RunError naming the call and the flag's name when flag < 0.
void check(int flag, const char* call, char* (*flag_name)(long int));

// Exceptions cannot cross SUNDIALS' C frames: callbacks park them here and return -1; the
// integrator rethrows after the SUNDIALS call returns.
struct ParkedError {
  std::exception_ptr error;
  template <class F>
  int guard(F&& f) noexcept {
    try {
      return f();
    } catch (...) {
      error = std::current_exception();
      return -1;
    }
  }
  void rethrow() {
    if (error) {
      auto e = error;
      error = nullptr;
      std::rethrow_exception(e);
    }
  }
};

}  // namespace crownsph::sun
