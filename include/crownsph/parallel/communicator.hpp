#pragma once
// The processes of one run (MPI ranks) and the few collective operations crownsph needs. A
// default-constructed Communicator is one process alone: every operation is then the identity
// and costs nothing, so the serial code paths are the parallel ones at size 1. Built without MPI
// (CROWNSPH_MPI=OFF), only that one exists.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace crownsph {

class Communicator {
 public:
  Communicator() = default;  // this process alone
  // Every process of the job (MPI_COMM_WORLD) when MPI is built in and initialised, else alone.
  static Communicator world();
  static bool mpi_built();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool alone() const { return size_ == 1; }
  bool root() const { return rank_ == 0; }

  // Reductions over every process (all of them get the result).
  double min(double v) const;
  double max(double v) const;
  long sum(long v) const;
  bool all(bool v) const;
  int max(int v) const;
  void min(std::vector<double>& v) const;  // element-wise, in place
  void sum(std::vector<long>& v) const;    // element-wise, in place
  void sum(std::vector<double>& v) const;  // element-wise, in place

  // Every process's `v`, in rank order, on every process.
  std::vector<double> all_gather(const std::vector<double>& v) const;
  // The message of the lowest-ranked process whose `message` is not empty, on every process
  // ("" when every one is): an error that one process found, raised on all of them alike.
  std::string first_message(const std::string& message) const;
  // Process `from`'s `v` on every process.
  void broadcast(std::vector<double>& v, int from = 0) const;
  void broadcast(std::string& s, int from = 0) const;
  // The concatenation, in rank order, of every process's `v` on the root (empty elsewhere).
  std::vector<double> gather(const std::vector<double>& v) const;
  std::vector<std::int64_t> gather(const std::vector<std::int64_t>& v) const;

  // Point-to-point exchange: send[q] goes to process q, and recv[q] (sized by the caller to what
  // q sends) receives q's. Only pairs with something to send take part; the caller's plan says
  // how much that is on both sides.
  void exchange(const std::vector<std::vector<double>>& send,
                std::vector<std::vector<double>>& recv) const;

  // The MPI_Comm handle's address (for N_VMake_MPIPlusX); null for a process alone.
  void* handle() const;

  // What this process has sent since it started (docs/performance.md, "Over processes"):
  // collective calls (reductions, broadcasts, gathers), point-to-point exchanges (one per
  // exchange() with another process), and the bytes they sent.
  struct Traffic {
    long collectives = 0, exchanges = 0;
    double bytes = 0;
  };
  static Traffic traffic();

 private:
  int rank_ = 0, size_ = 1;
  bool mpi_ = false;  // MPI_COMM_WORLD, not this process alone
};

// MPI_Init_thread / MPI_Finalize around main, when MPI is built in and the process was started by
// mpirun (or the environment asks for it); nothing otherwise.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

 private:
  bool started_ = false;
};

}  // namespace crownsph
