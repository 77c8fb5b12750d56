// The thread governor (issue 15, item 5): the run takes the cores other processes leave free.
#include <gtest/gtest.h>
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "crownsph/parallel/thread_governor.hpp"

using namespace crownsph;

TEST(Threads, CountFollowsTheFreeCores) {
  EXPECT_EQ(threads_for_load(2, 0.0, 2), 2);
  EXPECT_EQ(threads_for_load(2, 0.3, 2), 2);   // a light background job: both cores
  EXPECT_EQ(threads_for_load(2, 0.67, 2), 1);  // one busy loop sharing with our 2 threads
  EXPECT_EQ(threads_for_load(2, 1.0, 2), 1);
  EXPECT_EQ(threads_for_load(2, 3.0, 2), 1);   // never fewer than one
  EXPECT_EQ(threads_for_load(16, 4.0, 8), 8);  // never more than asked for
  EXPECT_EQ(threads_for_load(16, 10.0, 16), 6);
  EXPECT_EQ(threads_for_load(2, -1.0, 2), 2);  // unknown load: as asked
}

// A forked child that never sleeps is another process keeping a core busy: one sample over
// 0.3 s must see at least 0.4 cores of it (it gets at least half a core even with another test
// on the second core) and drop to one thread; the governor gives OpenMP its count back.
TEST(Threads, ABusyProcessTakesOneThreadAway) {
  if (usable_cores() < 2) GTEST_SKIP() << "needs 2 cores";
  const int before = omp_get_max_threads();
  {
    ThreadGovernor g(2, true);
    EXPECT_EQ(g.threads(), 2);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      volatile unsigned long k = 0;
      for (;;) k = static_cast<unsigned long>(k) + 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const int n = g.sample();
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
    EXPECT_GE(g.others(), 0.4);
    EXPECT_EQ(n, 1);
    EXPECT_EQ(omp_get_max_threads(), 1);
    const auto s = g.seconds_at();
    EXPECT_GT(s[2], 0.25);  // the 0.3 s before the sample were spent on 2 threads
  }
  EXPECT_EQ(omp_get_max_threads(), before);
}

TEST(Threads, FixedCountIgnoresTheLoad) {
  ThreadGovernor g(2, false);
  EXPECT_FALSE(g.adaptive());
  EXPECT_EQ(g.update(), 2);
  EXPECT_EQ(g.sample(), 2);
}
