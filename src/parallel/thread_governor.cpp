#include "crownsph/parallel/thread_governor.hpp"

#include <omp.h>
#include <sched.h>
#include <sys/resource.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace crownsph {

namespace {

double clock_seconds(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::vector<int> affinity_cpus() {
  std::vector<int> cpus;
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

// A cgroup v2 CPU quota ("200000 100000": two cores' worth), or 0 if none.
int cgroup_quota_cores() {
  std::ifstream in("/sys/fs/cgroup/cpu.max");
  std::string quota;
  double period = 0;
  if (!(in >> quota >> period) || quota == "max" || period <= 0) return 0;
  return std::max(1, static_cast<int>(std::ceil(std::stod(quota) / period)));
}

}  // namespace

int threads_for_load(int cores, double others, int max_threads) {
  const double free = cores - std::max(0.0, others);
  const int n = static_cast<int>(std::floor(free + 0.4));
  return std::clamp(n, 1, std::max(1, max_threads));
}

int usable_cores() {
  int n = static_cast<int>(affinity_cpus().size());
  if (n == 0) n = std::max(1, omp_get_num_procs());
  const int quota = cgroup_quota_cores();
  return quota > 0 ? std::min(n, quota) : n;
}

ThreadGovernor::ThreadGovernor(int max_threads, bool adaptive, double interval_s)
    : max_(std::max(1, max_threads)),
      cores_(usable_cores()),
      threads_(adaptive ? std::min(max_, cores_) : max_),
      omp_before_(omp_get_max_threads()),
      adaptive_(adaptive && max_ > 1),
      interval_(interval_s),
      cpus_(affinity_cpus()),
      seconds_at_(static_cast<std::size_t>(max_) + 1, 0.0) {
  omp_set_num_threads(threads_);
  last_ = read();
  since_ = last_.wall;
  if (!last_.ok) adaptive_ = false;  // no /proc/stat: keep the count asked for
}

ThreadGovernor::~ThreadGovernor() {
  omp_set_num_threads(omp_before_);
}

std::vector<double> ThreadGovernor::seconds_at() const {
  auto s = seconds_at_;
  s[static_cast<std::size_t>(threads_)] += clock_seconds(CLOCK_MONOTONIC) - since_;
  return s;
}

// CPU time of the affinity set's cores that was not idle, from /proc/stat (USER_HZ ticks).
// Niced processes yield to ours, so their time counts as free unless we are niced too.
ThreadGovernor::Reading ThreadGovernor::read() const {
  Reading r;
  r.wall = clock_seconds(CLOCK_MONOTONIC);
  r.own = clock_seconds(CLOCK_PROCESS_CPUTIME_ID);
  std::ifstream in("/proc/stat");
  if (!in) return r;
  const bool niced = getpriority(PRIO_PROCESS, 0) > 0;
  const double tick = 1.0 / static_cast<double>(sysconf(_SC_CLK_TCK));
  std::string line;
  int seen = 0;
  while (std::getline(in, line)) {
    int cpu = -1;
    if (std::sscanf(line.c_str(), "cpu%d", &cpu) != 1) continue;
    if (!std::binary_search(cpus_.begin(), cpus_.end(), cpu)) continue;
    std::istringstream s(line.substr(line.find(' ')));
    double user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
    s >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal;
    r.busy += tick * (user + (niced ? nice : 0) + system + irq + softirq + steal);
    ++seen;
  }
  r.ok = seen > 0;
  return r;
}

void ThreadGovernor::set_threads(int n) {
  const double now = clock_seconds(CLOCK_MONOTONIC);
  seconds_at_[static_cast<std::size_t>(threads_)] += now - since_;
  since_ = now;
  if (n == threads_) return;
  if (on_change) {
    char msg[200];
    std::snprintf(msg, sizeof msg,
                  "other processes keep %.1f of %d cores busy: running on %d thread%s (of %d)",
                  others_, cores_, n, n == 1 ? "" : "s", max_);
    on_change(msg);
  }
  threads_ = n;
  omp_set_num_threads(n);
}

int ThreadGovernor::sample() {
  const Reading now = read();
  const double dt = now.wall - last_.wall;
  if (now.ok && dt > 0) {
    others_ = std::max(0.0, (now.busy - last_.busy) - (now.own - last_.own)) / dt;
    last_ = now;
    decided_ = true;
    set_threads(adaptive_ ? threads_for_load(cores_, others_, max_) : max_);
  }
  return threads_;
}

int ThreadGovernor::update() {
  if (!adaptive_) return threads_;
  if (clock_seconds(CLOCK_MONOTONIC) - last_.wall < (decided_ ? interval_ : 0.05)) return threads_;
  return sample();
}

}  // namespace crownsph
