#pragma once
// Numbers on the command line, checked before the command runs (exit 2, naming the option and
// the accepted range), and the bounds the commands share. Apart from run_settings_options.h so
// that commands without the optimizer's settings (volume, sensors, import) can use them.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace silosense::app {

// For an unsigned option (a seed): CLI11 would take "-3" as a huge number, so a minus is refused.
CLI::Validator non_negative_integer();

// Numbers on the command line. CLI11's own checks (PositiveNumber, Range) let NaN through, since
// every comparison with NaN is false, and take "inf"; these read the text themselves and refuse
// both, and anything outside the range, with the accepted range and why:
//   --spacing: nan is not a finite number; give a number in [0, 1000] m (a length in the silo,
//   within 1 km) or auto
// `unit` follows the range in the message ("m", "deg"); `why` says where the bound comes from.
struct NumberRule {
  double min = 0.0;
  double max = 0.0;
  bool min_open = false;  // (min, max]: a value that must be positive
  std::string unit{};
  std::string why{};
};
CLI::Validator number_in(const NumberRule& rule);
// The same, or the word `word` (e.g. "auto" of --clearance); text that is neither a number nor
// the word is left to the command's own parser, whose message shows the accepted forms.
CLI::Validator word_or_number_in(const std::string& word, const NumberRule& rule);
// A whole number in [min, max], written in decimal digits.
CLI::Validator integer_in(std::int64_t min, std::int64_t max, const std::string& why = {});

// The bounds the commands share. Lengths stay within a kilometre (ten times the largest silos'
// height), angles within a turn each way.
inline constexpr double kMaxLengthM = 1000.0;
inline constexpr double kMaxAngleDeg = 360.0;
NumberRule length_rule(bool positive = false);  // [0, 1000] m, or (0, 1000] m
NumberRule signed_length_rule();                // [-1000, 1000] m
// Wall-clock periods (checkpoints, progress lines): positive, within a year.
inline const NumberRule kWallClockRule{0.0, 3.2e7, true, "s", "wall-clock seconds, within a year"};
// A coordinate of a dump's frame: io::kMaxDumpCoordinateM, the bound of the dump reader.
inline const NumberRule kDumpCoordinateRule{-1e6, 1e6, false, "m", "the dump's box bounds"};
// Threads and parallel jobs.
inline constexpr int kMaxThreads = 1024;

}  // namespace silosense::app
