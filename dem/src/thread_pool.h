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
// An exception thrown by a chunk is rethrown here once its loop has finished; the loops after
// it do not run.
std::size_t run_pool_loops(int threads, const PoolLoop* loops, std::size_t count);

}  // namespace silosense::dem
