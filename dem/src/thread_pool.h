#pragma once
// The engine's worker threads. A parallel loop is cut into chunks; each thread starts on a
// contiguous range of them and, when that is done, takes chunks from the far end of the others'
// ranges. On a shared machine the OS takes a core from a thread for milliseconds at a time: a
// fixed split then makes every join wait for that thread, whereas here the others finish its
// work and wait only for the one chunk it was in. A waiting thread spins for a few tens of
// microseconds (a join on an idle machine comes sooner than a futex wake-up would), then sleeps
// on a futex and leaves its core to whoever needs it: the descheduled thread itself, often.
#include <cstddef>

namespace silosense::dem {

// One loop: `chunks` pieces, `run(context, chunk, thread)` doing one of them on thread `thread`
// (0 is the caller; always below the team size). `first`, when set, holds team + 1 chunk indices:
// thread t starts with chunks [first[t], first[t + 1]); otherwise the split is even. `ran`, when
// set, holds team entries and receives how many chunks each thread ran.
struct PoolLoop {
  std::size_t chunks = 0;
  const std::size_t* first = nullptr;
  std::size_t* ran = nullptr;
  void (*run)(void* context, std::size_t chunk, std::size_t thread) = nullptr;
  void* context = nullptr;
};

// The team for `threads` threads: at least 1, at most 256.
inline std::size_t pool_team(int threads) {
  return threads < 1 ? 1 : threads > 256 ? 256 : static_cast<std::size_t>(threads);
}

// Runs the loops one after the other on pool_team(threads) threads, the caller among them (a
// loop starts once every chunk of the one before has finished; every chunk runs exactly once),
// and returns the team size used. The pool is the process's: loops started while it runs others
// (from another thread, or from inside a chunk) run on the calling thread alone, and return 1.
// So do loops while the pool's TeamGovernor finds the team slower than the caller alone
// (`follow_load`: false ignores it). An exception thrown by a chunk is rethrown here once its
// loop has finished; the loops after it do not run.
std::size_t run_pool_loops(int threads, const PoolLoop* loops, std::size_t count,
                           bool follow_load = true);

// Whether loops should run on the team or on their caller alone. On a machine with fewer free
// cores than threads, a team can be slower than one thread: each loop waits for the chunk of a
// thread the OS has descheduled, the more often the busier the machine. The governor measures
// the wall time per chunk of the way it has chosen over windows of kWindowS of loops, now and
// then tries the other way for one window, and takes it where it costs less than kMargin x the
// chosen way's last window. After a try that fails it waits twice as long before the next (from
// kFirstWaitS up to kMaxWaitS), so on a machine whose load does not change the tries cost a
// percent or so; a window that costs over kChange x the one before starts a try at once.
// Whichever way a loop runs, its results are the same. Times in seconds.
class TeamGovernor {
 public:
  static constexpr double kWindowS = 0.02;
  static constexpr double kMargin = 0.95;
  static constexpr double kFirstWaitS = 0.1;
  static constexpr double kMaxWaitS = 3.2;
  static constexpr double kChange = 1.3;

  // Whether the loops starting at `now` run on the team.
  bool use_team(double now);
  // Those loops, `chunks` in all, took `wall`.
  void record(double now, double wall, std::size_t chunks);

 private:
  static constexpr double kNever = 1e300;
  bool team_ = true;        // the way chosen
  bool trying_ = false;     // the window under way tries the other way
  double try_at_ = kNever;  // the next try (after the first window)
  double wait_ = kFirstWaitS;
  double cost_ = 0.0;                 // seconds per chunk of the chosen way, its last window
  double wall_ = 0.0, chunks_ = 0.0;  // the window under way
};

}  // namespace silosense::dem
