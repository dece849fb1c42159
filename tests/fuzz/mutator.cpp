// Mutations of text and binary inputs for the fuzz driver (tests/fuzz/fuzz_readers.cpp).
#include "mutator.h"

#include <algorithm>
#include <array>
#include <cstring>

namespace silosense::fuzz {

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::size_t Rng::below(std::size_t n) {
  return n == 0 ? 0 : static_cast<std::size_t>(next() % static_cast<std::uint64_t>(n));
}

std::uint64_t fnv1a(std::string_view bytes, std::uint64_t hash) {
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

std::uint64_t case_seed(std::uint64_t seed, std::string_view target, std::uint64_t index) {
  Rng mix(fnv1a(target) ^ (seed * 0x9e3779b97f4a7c15ULL));
  for (int i = 0; i < 2; ++i) mix.next();
  return mix.next() ^ (index * 0xd1b54a32d192ed03ULL);
}

namespace {

// Values at the edges of what a number can be, spliced where a number token stands.
constexpr std::array<std::string_view, 40> kBoundaryNumbers = {
    "nan",
    "-nan",
    "NaN",
    "inf",
    "-inf",
    "+inf",
    "Infinity",
    "1e308",
    "-1e308",
    "1e309",
    "-1e309",
    "1.7976931348623157e308",
    "4.9e-324",
    "2.2250738585072014e-308",
    "1e-320",
    "-0",
    "-0.0",
    "0",
    "0.0",
    "-1",
    "1",
    "2147483647",
    "2147483648",
    "-2147483649",
    "4294967296",
    "9223372036854775807",
    "9223372036854775808",
    "-9223372036854775808",
    "-9223372036854775809",
    "18446744073709551615",
    "18446744073709551616",
    "99999999999999999999999999999",
    "1e19",
    "0x7fffffff",
    "0b101",
    "0o17",
    "1_000",
    "1e",
    ".5",
    "5.",
};

// Characters that mean something to one of our formats (TOML, JSON, CSV, LAMMPS dumps).
constexpr std::string_view kSyntax = "[]{}\",=:.\n\r\t\\ #'-+eE0x_T Z/";
constexpr std::array<std::string_view, 13> kOpeners = {
    "[",   "{",  "[[", "a = [",  "a = {b = ", "{\"a\": ", "[[a]]\n",
    "[a.", ".a", "\"", "\'\'\'", "\"\"\"",    "ITEM: "};

constexpr std::array<std::uint64_t, 12> kBoundaryIntegers = {0ULL,
                                                             1ULL,
                                                             0x7fULL,
                                                             0x80ULL,
                                                             0xffULL,
                                                             0x7fffULL,
                                                             0xffffULL,
                                                             0x7fffffffULL,
                                                             0x80000000ULL,
                                                             0xffffffffULL,
                                                             0x7fffffffffffffffULL,
                                                             0xffffffffffffffffULL};

bool is_number_char(char c) {
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.' || c == 'e' || c == 'E' ||
         c == '_' || c == 'x' || c == 'n' || c == 'a' || c == 'i' || c == 'f';
}

bool is_boundary_char(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '=' || c == ',' || c == '[' || c == ':' ||
         c == '{' || c == '(';
}

// [begin, end) of a random chunk of at most `max_len` bytes (empty input: 0, 0).
std::pair<std::size_t, std::size_t> chunk(const std::string& s, Rng& rng, std::size_t max_len) {
  if (s.empty()) return {0, 0};
  const std::size_t begin = rng.below(s.size());
  const std::size_t len = 1 + rng.below(std::min(max_len, s.size() - begin));
  return {begin, begin + len};
}

// Line starts of `s`: index of each line's first byte.
std::vector<std::size_t> line_starts(const std::string& s) {
  std::vector<std::size_t> out{0};
  for (std::size_t i = 0; i + 1 < s.size(); ++i)
    if (s[i] == '\n') out.push_back(i + 1);
  return out;
}

std::pair<std::size_t, std::size_t> random_line(const std::string& s, Rng& rng) {
  const auto starts = line_starts(s);
  const std::size_t k = rng.below(starts.size());
  const std::size_t end = k + 1 < starts.size() ? starts[k + 1] : s.size();
  return {starts[k], end};
}

// A token boundary: a position just after a separator, found from a random start.
std::size_t token_boundary(const std::string& s, Rng& rng) {
  if (s.empty()) return 0;
  const std::size_t start = rng.below(s.size());
  for (std::size_t i = start; i < s.size(); ++i)
    if (is_boundary_char(s[i])) return i + 1;
  return start;
}

std::string at(std::size_t pos) { return "@" + std::to_string(pos); }

// Puts a boundary number where a number token starts near a token boundary (replacing it), or
// inserts it at the boundary when no number follows.
std::string boundary_number(std::string& s, Rng& rng) {
  const std::string_view value = kBoundaryNumbers[rng.below(kBoundaryNumbers.size())];
  std::size_t pos = token_boundary(s, rng);
  while (pos < s.size() && (s[pos] == ' ' || s[pos] == '\t')) ++pos;
  std::size_t end = pos;
  while (end < s.size() && is_number_char(s[end])) ++end;
  s.replace(pos, end - pos, value);
  return "number" + at(pos) + ":" + std::string(value);
}

std::string text_step(std::string& s, const std::vector<std::string>& corpus, Rng& rng,
                      const MutationOptions& options) {
  switch (rng.below(14)) {
    case 0: {  // flip one bit
      if (s.empty()) return "flip(empty)";
      const std::size_t p = rng.below(s.size());
      s[p] = static_cast<char>(s[p] ^ (1 << rng.below(8)));
      return "flip" + at(p);
    }
    case 1: {  // a syntax character, a NUL, or a byte that is not UTF-8
      if (s.empty()) return "char(empty)";
      const std::size_t p = rng.below(s.size());
      const std::size_t k = rng.below(kSyntax.size() + 3);
      s[p] = k < kSyntax.size() ? kSyntax[k] : "\0\xff\x80"[k - kSyntax.size()];
      return "char" + at(p);
    }
    case 2: {  // insert random bytes
      const std::size_t p = rng.below(s.size() + 1);
      std::string bytes(1 + rng.below(8), '\0');
      for (char& c : bytes) c = static_cast<char>(rng.below(256));
      s.insert(p, bytes);
      return "insert" + at(p);
    }
    case 3: {  // delete a chunk
      const auto [b, e] = chunk(s, rng, 64);
      s.erase(b, e - b);
      return "delete" + at(b) + "+" + std::to_string(e - b);
    }
    case 4: {  // duplicate a chunk, up to 8 times
      const auto [b, e] = chunk(s, rng, 256);
      const std::string piece = s.substr(b, e - b);
      const std::size_t times = 1 + rng.below(8), p = rng.below(s.size() + 1);
      for (std::size_t t = 0; t < times; ++t) s.insert(p, piece);
      return "dup" + at(b) + "+" + std::to_string(e - b) + "x" + std::to_string(times);
    }
    case 5: {  // splice a chunk of another corpus entry in
      const std::string& other = corpus[rng.below(corpus.size())];
      const auto [b, e] = chunk(other, rng, 512);
      const std::size_t p = rng.below(s.size() + 1);
      const std::size_t cut = rng.one_in(2) ? std::min(e - b, s.size() - p) : 0;
      s.replace(p, cut, other.substr(b, e - b));
      return "splice" + at(p);
    }
    case 6:
    case 7:
      return boundary_number(s, rng);
    case 8: {  // truncate
      const std::size_t p = rng.below(s.size() + 1);
      s.resize(p);
      return "truncate" + at(p);
    }
    case 9: {  // duplicate, delete or move a line
      const auto [b, e] = random_line(s, rng);
      const std::string line = s.substr(b, e - b);
      const std::size_t how = rng.below(3);
      if (how == 0) {
        s.insert(b, line);
        return "dupline" + at(b);
      }
      s.erase(b, e - b);
      if (how == 1) return "delline" + at(b);
      const auto [b2, e2] = random_line(s, rng);
      s.insert(b2, line);
      return "moveline" + at(b) + "->" + at(b2);
    }
    case 10: {  // a line of another corpus entry replaces one of this
      const std::string& other = corpus[rng.below(corpus.size())];
      const auto [ob, oe] = random_line(other, rng);
      const auto [b, e] = random_line(s, rng);
      s.replace(b, e - b, other.substr(ob, oe - ob));
      return "swapline" + at(b);
    }
    case 11: {  // bounded nesting: openers, balanced or not
      const std::size_t depth = 1 + rng.below(options.max_nesting);
      const std::string_view open = kOpeners[rng.below(kOpeners.size())];
      const std::size_t p = token_boundary(s, rng);
      std::string nest;
      for (std::size_t d = 0; d < depth; ++d) nest += open;
      if (rng.one_in(2) && (open == "[" || open == "{")) {
        nest += "1";
        for (std::size_t d = 0; d < depth; ++d) nest += open == "[" ? "]" : "}";
      }
      s.insert(p, nest);
      return "nest" + at(p) + ":" + std::string(open) + "x" + std::to_string(depth);
    }
    case 12: {  // a number token copied over another
      const std::size_t from = token_boundary(s, rng);
      std::size_t fe = from;
      while (fe < s.size() && is_number_char(s[fe])) ++fe;
      const std::string number = s.substr(from, fe - from);
      const std::size_t to = token_boundary(s, rng);
      std::size_t te = to;
      while (te < s.size() && is_number_char(s[te])) ++te;
      s.replace(to, te - to, number);
      return "copynumber" + at(from) + "->" + at(to);
    }
    default: {  // a long run of one byte (an overlong token or line)
      const std::size_t p = rng.below(s.size() + 1);
      const std::size_t len = 1 + rng.below(4096);
      s.insert(p, std::string(len, rng.one_in(2) ? '9' : 'a'));
      return "run" + at(p) + "+" + std::to_string(len);
    }
  }
}

// HDF5 keeps addresses and sizes in the file, so its mutations mostly overwrite in place.
std::string binary_step(std::string& s, const std::vector<std::string>& corpus, Rng& rng) {
  if (s.empty()) return "empty";
  // Half the edits land in the first 4 kB: the superblock, the root object header, the heaps.
  const std::size_t span = rng.one_in(2) ? std::min<std::size_t>(s.size(), 4096) : s.size();
  switch (rng.below(9)) {
    case 0:
    case 1: {
      const std::size_t p = rng.below(span);
      s[p] = static_cast<char>(s[p] ^ (1 << rng.below(8)));
      return "flip" + at(p);
    }
    case 2: {
      const std::size_t p = rng.below(span);
      s[p] = static_cast<char>(kBoundaryIntegers[rng.below(5)]);
      return "byte" + at(p);
    }
    case 3:
    case 4: {  // a 2-, 4- or 8-byte little-endian field set to a boundary integer
      const std::size_t width = std::size_t{2} << rng.below(3);
      if (s.size() < width) return "field(short)";
      const std::size_t p = rng.below(std::min(span, s.size() - width + 1));
      std::uint64_t v = kBoundaryIntegers[rng.below(kBoundaryIntegers.size())];
      if (rng.one_in(4)) v = s.size() + rng.below(3) - 1;  // about the end of the file
      for (std::size_t i = 0; i < width; ++i) s[p + i] = static_cast<char>((v >> (8 * i)) & 0xff);
      return "field" + at(p) + "w" + std::to_string(width);
    }
    case 5: {  // a chunk copied over another place of the file
      const auto [b, e] = chunk(s, rng, 64);
      const std::string piece = s.substr(b, e - b);
      const std::size_t p = rng.below(s.size() - piece.size() + 1);
      s.replace(p, piece.size(), piece);
      return "copy" + at(b) + "->" + at(p);
    }
    case 6: {  // the same bytes of another corpus entry (another file of the same format)
      const std::string& other = corpus[rng.below(corpus.size())];
      const auto [b, e] = chunk(other, rng, 256);
      if (b >= s.size()) return "splice(past end)";
      const std::size_t len = std::min(e - b, s.size() - b);
      s.replace(b, len, other.substr(b, len));
      return "splice" + at(b) + "+" + std::to_string(len);
    }
    case 7: {
      const std::size_t p = rng.below(s.size() + 1);
      s.resize(p);
      return "truncate" + at(p);
    }
    default: {  // insert or delete: every address after it is off
      const auto [b, e] = chunk(s, rng, 16);
      if (rng.one_in(2)) {
        s.erase(b, e - b);
        return "delete" + at(b);
      }
      s.insert(b, s.substr(b, e - b));
      return "dup" + at(b);
    }
  }
}

}  // namespace

Mutant mutate(const std::vector<std::string>& corpus, Rng& rng, const MutationOptions& options) {
  Mutant m;
  m.base = rng.below(corpus.size());
  m.bytes = corpus[m.base];
  // 1 to 8 edits, fewer more often: most cases stay near a valid input, where bugs hide.
  std::size_t edits = 1;
  while (edits < 8 && rng.one_in(2)) ++edits;
  for (std::size_t i = 0; i < edits; ++i) {
    m.steps.push_back(options.kind == InputKind::kText ? text_step(m.bytes, corpus, rng, options)
                                                       : binary_step(m.bytes, corpus, rng));
    if (m.bytes.size() > options.max_size) m.bytes.resize(options.max_size);
  }
  return m;
}

}  // namespace silosense::fuzz
