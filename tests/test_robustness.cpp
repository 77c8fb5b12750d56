// Runs that survive: resume (bit-identical for pc), interruption, SIGKILL at random moments,
// and clear errors for bad output folders and files.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "crownsph/io/output.hpp"

extern char** environ;
namespace fs = std::filesystem;
using namespace crownsph;

namespace {

const std::string kScene = std::string(CROWNSPH_SOURCE_DIR) + "/cases/paper_case2_coarse.toml";
// 1 ms of the coarse impact on one thread: ~2 s, five output frames; two pressure probes (one
// on the symmetry plane, which reads the mirror images too) write 20 rows of probes.csv.
const std::vector<std::string> kShort{
    "--set",
    "output.end_time=1e-3",
    "--set",
    "output.interval=2.5e-4",
    "--set",
    "probe=[{name = \"axis\", at = [0.0, 0.0]}, {name = \"side\", from = [0.045, 0.0], to = "
    "[0.045, 0.004]}]",
    "--set",
    "output.probe_interval=5e-5"};

pid_t spawn(std::vector<std::string> args) {
  args.insert(args.begin(), CROWNSPH_BINARY);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

int wait_exit(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

std::vector<std::string> run_args(const std::string& out) {
  std::vector<std::string> a{"run", kScene, "--out", out, "--overwrite"};
  a.insert(a.end(), kShort.begin(), kShort.end());
  return a;
}

fs::path fresh(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("crownsph_robust_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

void wait_for(const fs::path& file) {
  for (int k = 0; k < 2000 && !fs::exists(file); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

void expect_same_final_state(const fs::path& a, const fs::path& b) {
  const Frame fa = read_frame(a.string(), count_frames(a.string()) - 1);
  const Frame fb = read_frame(b.string(), count_frames(b.string()) - 1);
  EXPECT_EQ(fa.time, fb.time);
  EXPECT_EQ(fa.step, fb.step);
  EXPECT_EQ(fa.x, fb.x);  // bitwise
  EXPECT_EQ(fa.y, fb.y);
  EXPECT_EQ(fa.u, fb.u);
  EXPECT_EQ(fa.v, fb.v);
  EXPECT_EQ(fa.rho, fb.rho);
  // probes.csv: the rows a kill left past the last frame are dropped on resume, and the rows
  // after it are those of the uninterrupted run.
  std::ifstream pa(a / "probes.csv"), pb(b / "probes.csv");
  const std::string ta{std::istreambuf_iterator<char>(pa), std::istreambuf_iterator<char>()};
  const std::string tb{std::istreambuf_iterator<char>(pb), std::istreambuf_iterator<char>()};
  EXPECT_EQ(std::count(ta.begin(), ta.end(), '\n'), 22);  // header, t = 0 and 20 intervals
  EXPECT_EQ(ta, tb);
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The uninterrupted reference run, made once.
const fs::path& reference() {
  static const fs::path ref = [] {
    const fs::path d = fresh("reference");
    EXPECT_EQ(wait_exit(spawn(run_args(d.string()))), 0);
    return d;
  }();
  return ref;
}

}  // namespace

TEST(Robustness, InterruptThenResumeIsBitIdenticalForPc) {
  for (int sig : {SIGINT, SIGTERM}) {
    const fs::path d = fresh("interrupt" + std::to_string(sig));
    const pid_t pid = spawn(run_args(d.string()));
    wait_for(d / "frames" / "000001.h5");  // mid-run
    kill(pid, sig);
    EXPECT_EQ(wait_exit(pid), 128 + sig);
    const std::string summary = slurp(d / "summary.json");
    EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos);
    const std::size_t n = count_frames(d.string());
    ASSERT_GE(n, 2u);
    for (std::size_t k = 0; k < n; ++k)
      EXPECT_NO_THROW(read_frame(d.string(), k));  // every frame readable
    EXPECT_EQ(wait_exit(spawn({"run", "--resume", d.string()})), 0);
    expect_same_final_state(reference(), d);
    EXPECT_NE(slurp(d / "summary.json").find("\"status\": \"finished\""), std::string::npos);
    // Resuming a finished run changes nothing.
    const auto before = fs::last_write_time(d / "particles.h5");
    EXPECT_EQ(wait_exit(spawn({"run", "--resume", d.string()})), 0);
    EXPECT_EQ(fs::last_write_time(d / "particles.h5"), before);
    fs::remove_all(d);
  }
}

TEST(Robustness, SigkillAtRandomMomentsThenResume) {
  // 20 kills at random moments (bounded loop): after each, every frame named is readable and
  // --resume continues; the run finally completes bit-identical to the uninterrupted one.
  const fs::path d = fresh("kill");
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> ms(50, 600);
  std::vector<std::string> args = run_args(d.string());
  for (int k = 0; k < 20; ++k) {
    const pid_t pid = spawn(args);
    std::this_thread::sleep_for(std::chrono::milliseconds(ms(rng)));
    kill(pid, SIGKILL);
    wait_exit(pid);
    if (fs::exists(d / "particles.h5")) {
      const std::size_t n = count_frames(d.string());
      for (std::size_t f = 0; f < n; ++f)
        ASSERT_NO_THROW(read_frame(d.string(), f)) << "kill " << k << " frame " << f;
    }
    if (fs::exists(d / "scene.toml")) args = {"run", "--resume", d.string()};
  }
  ASSERT_EQ(wait_exit(spawn(fs::exists(d / "scene.toml")
                                ? std::vector<std::string>{"run", "--resume", d.string()}
                                : run_args(d.string()))),
            0);
  expect_same_final_state(reference(), d);
  fs::remove_all(d);
}

TEST(Robustness, ResumeWithAChangedSceneRefusesAndNamesTheKeys) {
  const fs::path d = fresh("changed");
  const pid_t pid = spawn(run_args(d.string()));
  wait_for(d / "frames" / "000001.h5");
  kill(pid, SIGINT);
  wait_exit(pid);
  std::string cmd = std::string(CROWNSPH_BINARY) + " run --resume " + d.string() + " " + kScene;
  for (const std::string& a : kShort) cmd += " '" + a + "'";  // the run's own overrides
  cmd += " --set physics.alpha_pi=0.5 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096] = {0};
  std::string out;
  while (fgets(buf, sizeof buf, p)) out += buf;
  EXPECT_EQ(WEXITSTATUS(pclose(p)), 2);
  EXPECT_NE(out.find("the scene differs from the run's in physics.alpha_pi"), std::string::npos)
      << out;
  std::vector<std::string> forced{"run", "--resume", d.string(), kScene};
  forced.insert(forced.end(), kShort.begin(), kShort.end());
  forced.insert(forced.end(), {"--set", "physics.alpha_pi=0.5", "--force"});
  EXPECT_EQ(wait_exit(spawn(forced)), 0);
  fs::remove_all(d);
}

TEST(Robustness, BadOutputFoldersAndFiles) {
  // A folder under a regular file cannot be created: a system error, exit 4.
  const fs::path file = fresh("notadir");
  std::ofstream(file.string()) << "x";
  std::vector<std::string> a = run_args((file / "sub").string());
  EXPECT_EQ(wait_exit(spawn(a)), 4);
  fs::remove(file);
  // A memory estimate above the scene's bound: refused with exit 2, nothing written.
  const fs::path m = fresh("memory");
  a = run_args(m.string());
  a.insert(a.end(), {"--set", "limits.max_memory_gb=0.01"});
  EXPECT_EQ(wait_exit(spawn(a)), 2);
  EXPECT_FALSE(fs::exists(m));
  // --resume on a folder that is not a run, and on a run whose particles.h5 is not ours.
  const fs::path empty = fresh("empty");
  fs::create_directories(empty);
  EXPECT_EQ(wait_exit(spawn({"run", "--resume", empty.string()})), 2);
  const fs::path bad = fresh("bad");
  const pid_t pid = spawn(run_args(bad.string()));
  wait_for(bad / "frames" / "000001.h5");
  kill(pid, SIGKILL);
  wait_exit(pid);
  std::ofstream(bad / "particles.h5", std::ios::trunc) << "not an HDF5 file";
  EXPECT_EQ(wait_exit(spawn({"run", "--resume", bad.string()})), 4);
  EXPECT_THROW(count_frames(bad.string()), std::exception);
  fs::remove_all(empty);
  fs::remove_all(bad);
}

TEST(Robustness, TruncatedFrameFileIsSkipped) {
  const fs::path d = fresh("truncated");
  ASSERT_EQ(wait_exit(spawn(run_args(d.string()))), 0);
  const std::size_t n = count_frames(d.string());
  ASSERT_EQ(n, 5u);
  fs::resize_file(d / "frames" / "000004.h5", 1000);  // as a full disk would leave it
  EXPECT_EQ(count_frames(d.string()), 4u);
  EXPECT_THROW(read_frame(d.string(), 4), std::exception);
  // Not finished any more as far as the frames go: resume rewrites the last frame.
  std::ofstream(d / "summary.json", std::ios::trunc) << "{\"status\": \"running\"}";
  EXPECT_EQ(wait_exit(spawn({"run", "--resume", d.string()})), 0);
  EXPECT_EQ(count_frames(d.string()), 5u);
  expect_same_final_state(reference(), d);
  fs::remove_all(d);
}
