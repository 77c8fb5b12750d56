// A run split over processes (MPI) against the same run on one process. Run by ctest under
// `mpirun -np 2` and `-np 3` (tests/CMakeLists.txt); every process runs every test, and the
// reference runs on one process happen on the root alone.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "crownsph/io/output.hpp"
#include "crownsph/parallel/communicator.hpp"
#include "crownsph/parallel/decomposition.hpp"
#include "crownsph/run/simulation.hpp"

namespace fs = std::filesystem;
using namespace crownsph;

namespace {

const Communicator& world() {
  static const Communicator c = Communicator::world();
  return c;
}

std::string scene_path(const std::string& name) {
  return std::string(CROWNSPH_SOURCE_DIR) + "/cases/" + name + ".toml";
}

// A fresh folder every process names alike (the root's pid), removed at the end of the test.
class SharedDir {
 public:
  explicit SharedDir(const std::string& tag) {
    std::vector<double> pid{static_cast<double>(::getpid())};
    world().broadcast(pid);
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = (fs::temp_directory_path() /
             ("crownsph_mpi_" + std::string(info->name()) + "_" + tag + "_" +
              std::to_string(static_cast<long>(pid[0])) + "_np" + std::to_string(world().size())))
                .string();
    if (world().root()) {
      fs::remove_all(path_);
      fs::create_directories(path_);
    }
    world().all(true);  // it exists before anyone writes
  }
  ~SharedDir() {
    world().all(true);  // nobody reads it any more
    if (world().root()) fs::remove_all(path_);
  }
  SharedDir(const SharedDir&) = delete;
  SharedDir& operator=(const SharedDir&) = delete;
  operator const std::string&() const { return path_; }

 private:
  std::string path_;
};

RunResult run(const Scene& s, const std::string& dir, const Communicator& comm, bool resume = false,
              double migrate_overshoot = 4.0) {
  Simulation sim(s);
  RunOptions opt;
  opt.out_dir = dir;
  opt.comm = comm;
  opt.resume = resume;
  opt.migrate_overshoot = migrate_overshoot;
  return sim.run(opt);
}

Frame last_frame(const std::string& dir) {
  const std::string h5 = dir + "/particles.h5";
  return read_frame(h5, count_frames(h5) - 1);
}

// The largest difference of the fluid state between two frames, relative to the state's
// scales: d0 for positions, U for velocities, rho0 for densities.
double worst_difference(const Frame& a, const Frame& b, const Scene& s) {
  const double d0 = s.d0, U = s.derived.U > 0 ? s.derived.U : 1.0, rho0 = s.fluid.rho0;
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.kind[i] != 0) continue;
    worst = std::max({worst, std::abs(a.x[i] - b.x[i]) / d0, std::abs(a.y[i] - b.y[i]) / d0,
                      std::abs(a.u[i] - b.u[i]) / U, std::abs(a.v[i] - b.v[i]) / U,
                      std::abs(a.rho[i] - b.rho[i]) / rho0});
  }
  return worst;
}

// The worst difference (printed: docs/running.md quotes it) is at most `bound` (0: the same
// bits).
void expect_close(const Frame& a, const Frame& b, const Scene& s, double bound,
                  const std::string& what) {
  const double d = worst_difference(a, b, s);
  std::printf("[ measured ] %s on %d processes: worst difference %.3g of the scales (bound %.0e)\n",
              what.c_str(), world().size(), d, bound);
  EXPECT_LE(d, bound) << what;
}

// The coarse case 2 (2 298 fluid particles, walls, symmetry plane, every term of the paper).
Scene coarse_case2(std::vector<std::string> sets) {
  return load_scene(scene_path("paper_case2_coarse"), sets);
}

}  // namespace

TEST(Mpi, RunsOnSeveralProcesses) {
  // Without this the tests below would compare one process with itself.
  EXPECT_GE(world().size(), 2);
}

// The parts of the processes gather back into the whole state, each particle once.
TEST(Mpi, PartsGatherBackIntoTheWholeState) {
  Simulation sim(coarse_case2({}));
  const Layout& L = sim.layout();
  const std::size_t nf = L.fluid.size();
  std::vector<double> y(5 * nf);
  pack_initial_state(L.fluid, y.data());
  const Decomposition d = decompose(L, y.data(), world());
  EXPECT_EQ(world().sum(static_cast<long>(d.fluid.size())), static_cast<long>(nf));
  EXPECT_EQ(world().sum(static_cast<long>(d.walls.size())), static_cast<long>(L.walls.size()));
  // Slabs of equal counts, up to the lattice column that an edge falls on (the film is 10 rows
  // deep and the drop 20 across: a column holds at most ~30 particles); bound: 3 columns.
  EXPECT_LT(d.imbalance(), 1.0 + 3.0 * 30 * world().size() / static_cast<double>(nf));
  const Layout local = local_layout(L, d, y.data());
  for (std::size_t k = 0; k < local.walls.size(); ++k)  // I-particles go with their foot
    ASSERT_GE(local.walls.foot[k], 0);
  const std::vector<double> part = local_part(y.data(), d);
  const std::vector<double> whole = gather_state(part.data(), d, world());
  if (world().root()) {
    EXPECT_EQ(whole, y);
  }
}

// pc at a fixed step, 100 steps of case 2 (the impact: the drop spreads through the film). Every
// neighbour list is sorted by the particles' global order (RightHandSide's keys), so every sum
// runs in the one-process order, and the answer is the same to the bit.
TEST(Mpi, PcAtAFixedStepGivesTheOneProcessAnswer) {
  const Scene s =
      coarse_case2({"integrator.dt=5e-7", "output.end_time=5e-5", "output.interval=2.5e-5"});
  const SharedDir many("many"), one("one");
  const RunResult r = run(s, many, world());
  EXPECT_EQ(r.status, "finished");
  EXPECT_EQ(r.stats.steps, 100);
  if (!world().root()) return;
  ASSERT_EQ(run(s, one, Communicator()).status, "finished");
  expect_close(last_frame(one), last_frame(many), s, 0.0, "pc, 100 fixed steps");
}

// ARKODE adaptive (Dormand-Prince at rtol 1e-5), its steps set by the error test alone (no
// stability cap, which would set them all), and CVODE Adams: f is the one-process f to the bit
// and the error tests' norm depends only on the values (sun::Vector), so both take the same
// steps with the same error-test outcomes, and give the same bits. (Before the norm was made
// so, the MPIPlusX norm's order of summation alone made CVODE take 490-512 steps where one
// process took 497.)
TEST(Mpi, AdaptiveIntegratorsTakeTheSameSteps) {
  for (const std::string method : {"arkode-erk", "cvode-adams"}) {
    std::vector<std::string> sets{"integrator.method=" + method, "output.end_time=3e-4",
                                  "output.interval=1.5e-4"};
    if (method == "arkode-erk") sets.push_back("integrator.stability_limit=false");
    if (method == "arkode-erk") sets.push_back("integrator.rtol=1e-5");
    const Scene s = coarse_case2(sets);
    const SharedDir many("many_" + method), one("one_" + method);
    const RunResult r = run(s, many, world());
    ASSERT_EQ(r.status, "finished") << method;
    EXPECT_EQ(r.stats.stability_limited_steps, 0) << method;
    if (!world().root()) continue;
    const RunResult r1 = run(s, one, Communicator());
    EXPECT_EQ(r.stats.steps, r1.stats.steps) << method;
    EXPECT_EQ(r.stats.error_test_failures, r1.stats.error_test_failures) << method;
    EXPECT_EQ(r.stats.rhs_evals, r1.stats.rhs_evals) << method;
    expect_close(last_frame(one), last_frame(many), s, 0.0, method + " adaptive");
  }
}

// Re-partitioning at every output stop (the overshoot test always due) moves particles between
// processes and resizes the integrator, and changes no bit: pc, and ERK with its steps capped
// by the stability bound (a minimum over the processes, exact), as in production runs.
TEST(Mpi, MigrationBetweenProcessesKeepsTheAnswer) {
  for (const std::string method : {"pc", "arkode-erk"}) {
    const Scene s = coarse_case2(
        {"integrator.method=" + method, "output.end_time=4e-4", "output.interval=1e-4"});
    const SharedDir many("many_" + method), one("one_" + method);
    const RunResult r = run(s, many, world(), false, -1.0);
    ASSERT_EQ(r.status, "finished") << method;
    EXPECT_EQ(r.migrations, 3) << method;  // one at each output stop but the last
    if (!world().root()) continue;
    const RunResult r1 = run(s, one, Communicator());
    EXPECT_EQ(r.stats.steps, r1.stats.steps) << method;
    expect_close(last_frame(one), last_frame(many), s, 0.0, "migrating " + method);
  }
}

// A run of one process interrupted (here: stopped at half time) and resumed on all of them,
// and the other way round, ends where the uninterrupted run on one process does, to the bit
// (pc, like a resume on one process).
TEST(Mpi, ResumesWithAnotherNumberOfProcesses) {
  const auto scene = [](const std::string& end) {
    return coarse_case2({"output.end_time=" + end, "output.interval=1e-4"});
  };
  const Scene half = scene("2e-4"), whole = scene("4e-4");
  const SharedDir a("one_then_many"), b("many_then_one"), ref("reference");
  if (world().root()) {
    EXPECT_EQ(run(half, a, Communicator()).status, "finished");
  }
  world().all(true);
  RunResult r = run(whole, a, world(), true);
  ASSERT_EQ(r.status, "finished");
  EXPECT_NEAR(r.resumed_from, 2e-4, 1e-12);
  ASSERT_EQ(run(half, b, world()).status, "finished");
  if (!world().root()) return;
  r = run(whole, b, Communicator(), true);
  ASSERT_EQ(r.status, "finished");
  ASSERT_EQ(run(whole, ref, Communicator()).status, "finished");
  const Frame f = last_frame(ref);
  EXPECT_NEAR(f.time, 4e-4, 1e-12);
  expect_close(f, last_frame(a), whole, 0.0, "resumed from 1 process");
  expect_close(f, last_frame(b), whole, 0.0, "resumed on 1 process");
}

int main(int argc, char** argv) {
  const MpiSession mpi(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  // Only the root reports; a failure on any process still fails the job (its exit status).
  if (!world().root()) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  return RUN_ALL_TESTS();
}
