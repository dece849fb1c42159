// The engine's thread pool (dem/src/thread_pool.h): every chunk runs exactly once whatever the
// team, a thread held up in a chunk leaves the rest of its range to the others, loops started
// inside a chunk or from another thread run on their caller, and a chunk's exception reaches
// the caller.
#include "thread_pool.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <thread>
#include <vector>

#include "parallel_for.h"

namespace dem = silosense::dem;

namespace {

// A PoolLoop over `f(chunk, thread)`.
template <class F>
dem::PoolLoop loop_of(std::size_t chunks, F& f, std::size_t* ran = nullptr,
                      const std::size_t* first = nullptr) {
  return dem::detail::pool_loop(chunks, f, first, ran);
}

}  // namespace

// Many short loops in a row on 1-4 threads (a step is three): each chunk once, each thread index
// within the team, and the second loop of a job sees all of the first one's writes.
TEST(ThreadPool, EveryChunkOnceInOrderOfLoops) {
  for (int threads : {1, 2, 3, 4}) {
    const std::size_t team = dem::pool_team(threads);
    for (int job = 0; job < 300; ++job) {
      const std::size_t chunks = 1 + static_cast<std::size_t>(job % 97);
      std::vector<std::atomic<int>> once(chunks);
      std::vector<int> value(chunks, 0);
      std::atomic<bool> bad_thread{false}, saw_unfinished{false};
      auto first = [&](std::size_t c, std::size_t t) {
        if (t >= team) bad_thread = true;
        ++once[c];
        value[c] = static_cast<int>(c) + 1;
      };
      auto second = [&](std::size_t c, std::size_t) {
        for (std::size_t k = 0; k < chunks; ++k) {
          if (value[k] != static_cast<int>(k) + 1) saw_unfinished = true;
        }
        ++once[c];
      };
      std::vector<std::size_t> ran(team, 0);
      const dem::PoolLoop loops[2] = {loop_of(chunks, first, ran.data()), loop_of(chunks, second)};
      const std::size_t used = dem::run_pool_loops(threads, loops, 2, false);
      ASSERT_EQ(used, team) << threads;
      std::size_t total = 0;
      for (std::size_t r : ran) total += r;
      ASSERT_EQ(total, chunks);
      for (std::size_t c = 0; c < chunks; ++c) ASSERT_EQ(once[c].load(), 2) << c;
      ASSERT_FALSE(bad_thread.load());
      ASSERT_FALSE(saw_unfinished.load());
    }
  }
}

// A thread held up in a chunk (as when the OS takes its core) does not hold up the rest of its
// range: the caller runs every other chunk, and the loop ends when the held one does.
TEST(ThreadPool, OthersTakeTheRangeOfAHeldUpThread) {
  const std::size_t chunks = 64;
  std::atomic<bool> started{false};
  auto f = [&](std::size_t, std::size_t t) {
    if (t == 1 && !started.exchange(true)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    } else if (t == 0) {
      // Wait (up to 2 s on a busy machine) until thread 1 is in its chunk.
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
      while (!started && std::chrono::steady_clock::now() < until) std::this_thread::yield();
    }
  };
  std::vector<std::size_t> ran(2, 0);
  const dem::PoolLoop loop = loop_of(chunks, f, ran.data());
  ASSERT_EQ(dem::run_pool_loops(2, &loop, 1, false), 2u);
  ASSERT_TRUE(started.load()) << "thread 1 never ran";
  EXPECT_EQ(ran[0], chunks - 1);
  EXPECT_EQ(ran[1], 1u);
}

// A loop started inside a chunk, or while another thread runs one, runs on its caller alone.
TEST(ThreadPool, NestedAndConcurrentLoopsRunOnTheirCaller) {
  std::atomic<int> inner_total{0};
  std::atomic<bool> inner_parallel{false};
  auto outer = [&](std::size_t, std::size_t) {
    std::vector<std::size_t> ran(2, 0);
    auto inner = [&](std::size_t, std::size_t t) {
      if (t != 0) inner_parallel = true;
      ++inner_total;
    };
    const dem::PoolLoop loop = loop_of(10, inner, ran.data());
    if (dem::run_pool_loops(2, &loop, 1, false) != 1) inner_parallel = true;
  };
  const dem::PoolLoop loop = loop_of(8, outer);
  dem::run_pool_loops(2, &loop, 1, false);
  EXPECT_EQ(inner_total.load(), 80);
  EXPECT_FALSE(inner_parallel.load());

  // Two threads each running many loops: all chunks run, whoever gets the pool.
  std::atomic<long> sum{0};
  auto add = [&](std::size_t c, std::size_t) { sum += static_cast<long>(c); };
  auto many = [&] {
    for (int k = 0; k < 200; ++k) {
      const dem::PoolLoop l = loop_of(50, add);
      dem::run_pool_loops(2, &l, 1);
    }
  };
  std::thread other(many);
  many();
  other.join();
  EXPECT_EQ(sum.load(), 2L * 200 * (49 * 50 / 2));
}

// An exception thrown in a chunk on any thread reaches the caller after its loop has finished;
// the loops after it do not run, and the pool works on afterwards.
TEST(ThreadPool, ChunkExceptionReachesTheCaller) {
  std::atomic<int> count{0}, after{0};
  auto throwing = [&](std::size_t c, std::size_t) {
    ++count;
    if (c == 37) throw std::runtime_error("chunk 37");
  };
  auto next = [&](std::size_t, std::size_t) { ++after; };
  const dem::PoolLoop loops[2] = {loop_of(64, throwing), loop_of(64, next)};
  EXPECT_THROW(dem::run_pool_loops(2, loops, 2, false), std::runtime_error);
  EXPECT_EQ(count.load(), 64);
  EXPECT_EQ(after.load(), 0);
  const dem::PoolLoop again = loop_of(64, next);
  EXPECT_EQ(dem::run_pool_loops(2, &again, 1, false), 2u);
  EXPECT_EQ(after.load(), 64);
}

// parallel_for, parallel_max and the CSR-style loops give the serial results on any team.
TEST(ThreadPool, ParallelForAndMaxMatchSerial) {
  const std::size_t n = 100000;
  std::vector<double> x(n);
  double serial = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = static_cast<double>((i * 7919) % 100003);
    serial = std::max(serial, x[i]);
  }
  for (int threads : {1, 2, 3, 8}) {
    std::vector<int> hits(n, 0);
    dem::parallel_for(threads, n, [&](std::size_t i) { ++hits[i]; });
    for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(hits[i], 1) << i;
    EXPECT_EQ(dem::parallel_max(threads, n, [&](std::size_t i) { return x[i]; }), serial);
  }
}

// The governor keeps the team while it is the faster way, runs loops alone while that is (the
// busy machine of a 2-thread run), and comes back to the team within kMaxWaitS and a window or
// two once the team is faster again; the tries of the other way cost a few percent of the time.
TEST(TeamGovernor, FollowsTheFasterWay) {
  dem::TeamGovernor g;
  double now = 0.0;
  // Runs jobs of 32 chunks for `duration`, each taking `team` or `alone` seconds; returns the
  // fraction of the time spent alone.
  auto jobs = [&](double team, double alone, double duration) {
    double spent_alone = 0.0;
    for (const double end = now + duration; now < end;) {
      const double wall = g.use_team(now) ? team : alone;
      if (wall == alone) spent_alone += wall;
      now += wall;
      g.record(now, wall, 32);
    }
    return spent_alone / duration;
  };
  EXPECT_LT(jobs(1e-3, 1.8e-3, 10.0), 0.03);  // an idle machine: the team, alone 1.8x slower
  EXPECT_TRUE(g.use_team(now));
  EXPECT_GT(jobs(2.5e-3, 2e-3, 10.0), 0.9);  // a busy one: alone
  EXPECT_FALSE(g.use_team(now));
  jobs(1e-3, 1.8e-3, dem::TeamGovernor::kMaxWaitS + 2 * dem::TeamGovernor::kWindowS + 0.01);
  EXPECT_TRUE(g.use_team(now));
  EXPECT_LT(jobs(1e-3, 1.8e-3, 10.0), 0.03);
}
