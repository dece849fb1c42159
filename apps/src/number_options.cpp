#include "number_options.h"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>

namespace silosense::app {

namespace {

// "[0, 1000] m", "(0, 1000] m".
std::string range_text(const NumberRule& r) {
  return fmt::format("{}{:g}, {:g}]{}{}", r.min_open ? "(" : "[", r.min, r.max,
                     r.unit.empty() ? "" : " ", r.unit);
}

std::string accepted(const NumberRule& r) {
  return fmt::format("give a number in {}{}", range_text(r),
                     r.why.empty() ? "" : " (" + r.why + ")");
}

// The problem with `text` as a number under `r`, or "".
std::string number_problem(const std::string& text, const NumberRule& r) {
  std::string_view t(text);
  if (t.size() > 1 && t.front() == '+') t.remove_prefix(1);
  double v = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (end != t.data() + t.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
    return fmt::format("'{}' is not a number; {}", text, accepted(r));
  if (ec == std::errc::result_out_of_range || !std::isfinite(v))
    return fmt::format("{} is not a finite number; {}", text, accepted(r));
  const bool low = r.min_open ? !(v > r.min) : !(v >= r.min);
  if (low || !(v <= r.max)) return fmt::format("{} is out of range; {}", text, accepted(r));
  return "";
}

}  // namespace

CLI::Validator number_in(const NumberRule& rule) {
  return CLI::Validator([rule](std::string& text) { return number_problem(text, rule); },
                        "FLOAT in " + range_text(rule));
}

CLI::Validator word_or_number_in(const std::string& word, const NumberRule& rule) {
  return CLI::Validator(
      [word, rule](std::string& text) {
        if (text == word) return std::string();
        // Text that is no number at all is left to the command, whose message shows the forms.
        double v = 0.0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        if (end != text.data() + text.size() || text.empty()) return std::string();
        const std::string p = number_problem(text, rule);
        return p.empty() ? p : p + " or " + word;
      },
      fmt::format("{} or FLOAT in {}", word, range_text(rule)));
}

CLI::Validator integer_in(std::int64_t min, std::int64_t max, const std::string& why) {
  return CLI::Validator(
      [min, max, why](std::string& text) {
        std::string_view t(text);
        if (t.size() > 1 && t.front() == '+') t.remove_prefix(1);
        std::int64_t v = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        const std::string give = fmt::format("give a whole number in [{}, {}]{}", min, max,
                                             why.empty() ? "" : " (" + why + ")");
        if (end != t.data() + t.size() || t.empty() ||
            (ec != std::errc() && ec != std::errc::result_out_of_range))
          return fmt::format("'{}' is not a whole number; {}", text, give);
        if (ec == std::errc::result_out_of_range || v < min || v > max)
          return fmt::format("{} is out of range; {}", text, give);
        return std::string();
      },
      fmt::format("INT in [{}, {}]", min, max));
}

NumberRule length_rule(bool positive) {
  return {0.0, kMaxLengthM, positive, "m", "a length in the silo, within 1 km"};
}

NumberRule signed_length_rule() {
  return {-kMaxLengthM, kMaxLengthM, false, "m", "a length in the silo, within 1 km"};
}

CLI::Validator non_negative_integer() {
  return CLI::Validator(
      [](std::string& text) {
        return text.find('-') == std::string::npos
                   ? std::string()
                   : std::string("expected a non-negative integer, e.g. 1");
      },
      "NONNEGATIVE");
}

}  // namespace silosense::app
