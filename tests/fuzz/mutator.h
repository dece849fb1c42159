#pragma once
// The fuzz driver's mutations: a seeded generator of its own (the same bits on every compiler
// and library, so that `--seed S --case N` rebuilds the same input anywhere) and the edits it
// applies to a corpus entry. Each case draws from a generator seeded by (seed, target, case), so
// a case never depends on the cases before it.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace silosense::fuzz {

// SplitMix64 (Steele, Lea and Flood, OOPSLA 2014): small, fast, and good enough to pick edits.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  // Uniform in [0, n); 0 when n is 0.
  std::size_t below(std::size_t n);
  bool one_in(std::size_t n) { return below(n) == 0; }

 private:
  std::uint64_t state_;
};

// FNV-1a, for the per-case seed and the corpus digest printed with each run.
std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash = 0xcbf29ce484222325ULL);
std::uint64_t case_seed(std::uint64_t seed, std::string_view target, std::uint64_t index);

enum class InputKind { kText, kBinary };

struct MutationOptions {
  InputKind kind = InputKind::kText;
  // A mutated input longer than this is cut to it (duplications stay bounded).
  std::size_t max_size = 1 << 18;
  // Nesting a mutation may add at once: well below the readers' depth limits, so the cases
  // explore the parsers rather than only their limits (one regression input per format holds
  // the deep case).
  std::size_t max_nesting = 200;
};

// One mutated input: `base` (an index into `corpus`) edited by a few mutations; `steps`
// says which, for the failure report ("flip@120 boundary@88:nan ...").
struct Mutant {
  std::string bytes;
  std::size_t base = 0;
  std::vector<std::string> steps;
};

Mutant mutate(const std::vector<std::string>& corpus, Rng& rng, const MutationOptions& options);

}  // namespace silosense::fuzz
