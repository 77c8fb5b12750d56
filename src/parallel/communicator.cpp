#include "crownsph/parallel/communicator.hpp"

#include <cstdlib>
#include <type_traits>

#include "crownsph/error.hpp"

#ifdef CROWNSPH_HAVE_MPI
#include <mpi.h>
#endif

namespace crownsph {

#ifdef CROWNSPH_HAVE_MPI

namespace {

MPI_Comm world_comm = MPI_COMM_WORLD;  // its address is what N_VMake_MPIPlusX takes
Communicator::Traffic sent;            // only the main thread calls MPI (MPI_THREAD_FUNNELED)

void check(int rc, const char* call) {
  if (rc != MPI_SUCCESS)
    throw SystemError(std::string(call) + " failed (MPI error " + std::to_string(rc) + ")");
}

// A collective call (counted in traffic()): reduction, broadcast, gather.
void collective(int rc, const char* call) {
  ++sent.collectives;
  check(rc, call);
}

// Started by a launcher: Open MPI's mpirun, or any PMI/PMIx one (Slurm's srun, MPICH's Hydra).
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

template <class T>
MPI_Datatype type_of();
template <>
MPI_Datatype type_of<double>() {
  return MPI_DOUBLE;
}
template <>
MPI_Datatype type_of<std::int64_t>() {
  return MPI_INT64_T;
}
static_assert(std::is_same_v<long, std::int64_t>, "long reductions go as MPI_INT64_T");
template <>
MPI_Datatype type_of<int>() {
  return MPI_INT;
}

template <class T>
std::vector<T> gather_to_root(const std::vector<T>& v, int rank, int size) {
  const int n = static_cast<int>(v.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), offsets(counts.size());
  collective(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, world_comm), "MPI_Gather");
  std::vector<T> out;
  if (rank == 0) {
    int total = 0;
    for (std::size_t q = 0; q < counts.size(); ++q) offsets[q] = total, total += counts[q];
    out.resize(static_cast<std::size_t>(total));
  }
  collective(MPI_Gatherv(v.data(), n, type_of<T>(), out.data(), counts.data(), offsets.data(),
                         type_of<T>(), 0, world_comm),
             "MPI_Gatherv");
  return out;
}

}  // namespace

bool Communicator::mpi_built() {
  return true;
}

Communicator Communicator::world() {
  Communicator c;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) return c;
  c.mpi_ = true;
  MPI_Comm_rank(world_comm, &c.rank_);
  MPI_Comm_size(world_comm, &c.size_);
  return c;
}

// Every reduction: in place over n values of this process, the result on all of them.
template <class T>
void allreduce(T* v, std::size_t n, MPI_Op op) {
  if (n == 0) return;
  collective(MPI_Allreduce(MPI_IN_PLACE, v, static_cast<int>(n), type_of<T>(), op, world_comm),
             "MPI_Allreduce");
}
template <class T>
T reduced(T v, MPI_Op op, bool alone) {
  if (!alone) allreduce(&v, 1, op);
  return v;
}

double Communicator::min(double v) const {
  return reduced(v, MPI_MIN, alone());
}
double Communicator::max(double v) const {
  return reduced(v, MPI_MAX, alone());
}
long Communicator::sum(long v) const {
  return reduced(v, MPI_SUM, alone());
}
int Communicator::max(int v) const {
  return reduced(v, MPI_MAX, alone());
}
bool Communicator::all(bool v) const {
  int in = v ? 1 : 0;
  if (!alone()) allreduce(&in, 1, MPI_LAND);
  return in != 0;
}
void Communicator::min(std::vector<double>& v) const {
  if (!alone()) allreduce(v.data(), v.size(), MPI_MIN);
}
void Communicator::sum(std::vector<long>& v) const {
  if (!alone()) allreduce(v.data(), v.size(), MPI_SUM);
}
void Communicator::sum(std::vector<double>& v) const {
  if (!alone()) allreduce(v.data(), v.size(), MPI_SUM);
}

std::string Communicator::first_message(const std::string& message) const {
  if (alone()) return message;
  const int from = -max(message.empty() ? -size_ : -rank_);  // size_: none has one
  if (from == size_) return {};
  std::string m = message;
  broadcast(m, from);
  return m;
}

std::vector<double> Communicator::all_gather(const std::vector<double>& v) const {
  if (alone()) return v;
  const int n = static_cast<int>(v.size());
  std::vector<int> counts(static_cast<std::size_t>(size_)), offsets(counts.size());
  collective(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, world_comm), "MPI_Allgather");
  int total = 0;
  for (std::size_t q = 0; q < counts.size(); ++q) offsets[q] = total, total += counts[q];
  std::vector<double> out(static_cast<std::size_t>(total));
  collective(MPI_Allgatherv(v.data(), n, MPI_DOUBLE, out.data(), counts.data(), offsets.data(),
                            MPI_DOUBLE, world_comm),
             "MPI_Allgatherv");
  return out;
}

void Communicator::broadcast(std::vector<double>& v, int from) const {
  if (alone()) return;
  long n = static_cast<long>(v.size());
  collective(MPI_Bcast(&n, 1, MPI_LONG, from, world_comm), "MPI_Bcast");
  v.resize(static_cast<std::size_t>(n));
  collective(MPI_Bcast(v.data(), static_cast<int>(n), MPI_DOUBLE, from, world_comm), "MPI_Bcast");
}

void Communicator::broadcast(std::string& s, int from) const {
  if (alone()) return;
  long n = static_cast<long>(s.size());
  collective(MPI_Bcast(&n, 1, MPI_LONG, from, world_comm), "MPI_Bcast");
  s.resize(static_cast<std::size_t>(n));
  collective(MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, from, world_comm), "MPI_Bcast");
}

std::vector<double> Communicator::gather(const std::vector<double>& v) const {
  return alone() ? v : gather_to_root(v, rank_, size_);
}
std::vector<std::int64_t> Communicator::gather(const std::vector<std::int64_t>& v) const {
  return alone() ? v : gather_to_root(v, rank_, size_);
}

void Communicator::exchange(const std::vector<std::vector<double>>& send,
                            std::vector<std::vector<double>>& recv) const {
  if (alone()) return;
  std::vector<MPI_Request> req;
  req.reserve(2 * static_cast<std::size_t>(size_));
  for (int q = 0; q < size_; ++q) {
    auto& r = recv[static_cast<std::size_t>(q)];
    if (q == rank_ || r.empty()) continue;
    req.emplace_back();
    check(
        MPI_Irecv(r.data(), static_cast<int>(r.size()), MPI_DOUBLE, q, 0, world_comm, &req.back()),
        "MPI_Irecv");
  }
  for (int q = 0; q < size_; ++q) {
    const auto& s = send[static_cast<std::size_t>(q)];
    if (q == rank_ || s.empty()) continue;
    req.emplace_back();
    ++sent.exchanges;
    sent.bytes += 8.0 * static_cast<double>(s.size());
    check(
        MPI_Isend(s.data(), static_cast<int>(s.size()), MPI_DOUBLE, q, 0, world_comm, &req.back()),
        "MPI_Isend");
  }
  check(MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
}

void* Communicator::handle() const {
  return mpi_ ? &world_comm : nullptr;
}

Communicator::Traffic Communicator::traffic() {
  return sent;
}

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  int provided = 0;  // OpenMP threads inside a rank never call MPI
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  started_ = true;
}

MpiSession::~MpiSession() {
  if (started_) MPI_Finalize();
}

#else  // built without MPI: one process

bool Communicator::mpi_built() {
  return false;
}
Communicator Communicator::world() {
  return {};
}
double Communicator::min(double v) const {
  return v;
}
double Communicator::max(double v) const {
  return v;
}
long Communicator::sum(long v) const {
  return v;
}
int Communicator::max(int v) const {
  return v;
}
bool Communicator::all(bool v) const {
  return v;
}
void Communicator::min(std::vector<double>&) const {}
void Communicator::sum(std::vector<long>&) const {}
void Communicator::sum(std::vector<double>&) const {}
std::vector<double> Communicator::all_gather(const std::vector<double>& v) const {
  return v;
}
void Communicator::broadcast(std::vector<double>&, int) const {}
void Communicator::broadcast(std::string&, int) const {}
std::vector<double> Communicator::gather(const std::vector<double>& v) const {
  return v;
}
std::vector<std::int64_t> Communicator::gather(const std::vector<std::int64_t>& v) const {
  return v;
}
void Communicator::exchange(const std::vector<std::vector<double>>&,
                            std::vector<std::vector<double>>&) const {}
std::string Communicator::first_message(const std::string& message) const {
  return message;
}
Communicator::Traffic Communicator::traffic() {
  return {};
}
void* Communicator::handle() const {
  return nullptr;
}
MpiSession::MpiSession(int&, char**&) {}
MpiSession::~MpiSession() = default;

#endif

}  // namespace crownsph
