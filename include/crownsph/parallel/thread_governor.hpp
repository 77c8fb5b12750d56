#pragma once
// How many OpenMP threads a run uses, chosen from the cores that other processes leave free
// (docs/performance.md, "Shared machines").
//
// Why: every evaluation of f runs about ten parallel loops, each ending in a barrier. When
// another process keeps a core busy, the scheduler deschedules one of crownsph's threads for a
// time slice (milliseconds) and every barrier waits for it, while an evaluation of the coarse
// scenes takes about a millisecond: a 2-thread run became 3-5x slower than a 1-thread run.
// The governor measures, every `interval` of wall time, how many cores' worth of CPU time the
// other processes took (from /proc/stat, less this process's own CPU time), and runs on the
// cores left. f gives the same bits on any number of threads, so the results do not depend on
// the load.
#include <functional>
#include <string>
#include <vector>

namespace crownsph {

// The thread count for `cores` usable cores of which other processes keep `others` cores'
// worth busy: an extra thread only where at least 0.6 of a core is free for it, never fewer
// than 1 nor more than `max_threads`.
int threads_for_load(int cores, double others, int max_threads);

// The cores this process may run on: its CPU affinity set, capped by a cgroup (v2) CPU quota.
int usable_cores();

class ThreadGovernor {
 public:
  // adaptive = false: always max_threads (the --fixed-threads option, benchmarks).
  ThreadGovernor(int max_threads, bool adaptive, double interval_s = 0.2);
  ~ThreadGovernor();  // gives OpenMP back the thread count it had
  ThreadGovernor(const ThreadGovernor&) = delete;
  ThreadGovernor& operator=(const ThreadGovernor&) = delete;

  // Called before each evaluation: cheap (one clock read) except once per interval, when it
  // re-measures the load and sets OpenMP's thread count. Returns the threads in use.
  int update();
  // Measures the load since the last sample now and sets the thread count (update() calls it
  // once an interval has passed; tests call it directly).
  int sample();

  int threads() const { return threads_; }
  int max_threads() const { return max_; }
  int cores() const { return cores_; }
  bool adaptive() const { return adaptive_; }
  // Cores' worth of CPU time the other processes used over the last interval; -1 if unknown
  // (no /proc/stat).
  double others() const { return others_; }
  // Wall seconds spent at each thread count so far: seconds_at()[n] for n threads.
  std::vector<double> seconds_at() const;
  // Called with a one-line message when the thread count changes because of the load.
  std::function<void(const std::string&)> on_change;

 private:
  struct Reading {
    double wall = 0, busy = 0, own = 0;  // [s]: wall clock, busy CPU time of the cores, ours
    bool ok = false;
  };
  Reading read() const;
  void set_threads(int n);

  int max_, cores_, threads_, omp_before_;
  bool adaptive_;
  double interval_;
  double others_ = -1;
  std::vector<int> cpus_;  // the CPUs of the affinity set (their lines in /proc/stat)
  Reading last_;
  bool decided_ = false;  // the first decision comes after 50 ms, the later ones per interval
  double since_ = 0;      // wall clock of the last change of thread count
  std::vector<double> seconds_at_;
};

}  // namespace crownsph
