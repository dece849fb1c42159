#include "silo_progress.h"

namespace silosense::scenario {

void advance_counted(dem::Engine& e, double seconds, Reporter& rep) {
  const std::int64_t before = e.step_index();
  e.advance(seconds);
  rep.count(e, e.step_index() - before);
}

}  // namespace silosense::scenario
