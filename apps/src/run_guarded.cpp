#include "run_guarded.h"

#include <fmt/core.h>

#include <cstdio>
#include <exception>
#include <new>

#include "silosense/io/errors.h"

namespace silosense::app {

int run_guarded(const CommandAction& action) {
  try {
    return action();
  } catch (const io::InputError& e) {
    for (const auto& line : e.problems()) fmt::print(stderr, "error: {}\n", line);
    return kExitBadInput;
  } catch (const io::RuntimeFailure& e) {
    fmt::print(stderr, "failure: {}\n", e.what());
    return kExitFailure;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "failure: out of memory; try a smaller scenario or fewer frames\n");
    return kExitFailure;
  } catch (const std::exception& e) {
    fmt::print(stderr, "failure: {}\n", e.what());
    return kExitFailure;
  }
}

int not_yet_available(const char* command, const char* issue) {
  fmt::print(stderr,
             "silosense {}: not available yet in this version (tracked in issue {}); "
             "nothing was computed\n",
             command, issue);
  return kExitFailure;
}

}  // namespace silosense::app
