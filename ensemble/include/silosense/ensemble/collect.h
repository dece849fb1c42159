#pragma once
// Gathers the members a workflow engine ran (`silosense ensemble collect DIR`): each member's
// status in DIR/ensemble.json is set from its files, so that optimize, evaluate and report,
// which read the members marked done, see what the engine finished.
#include <string>
#include <vector>

#include "silosense/io/ensemble_file.h"

namespace silosense::ensemble {

struct CollectSummary {
  int members = 0;
  int done = 0;
  // "NAME: why" for each member without its run and surface files (the last error of its log,
  // or "not run").
  std::vector<std::string> missing;
};

// A member whose run and surface files exist is done; one without them is failed, with the last
// error of its log, or pending when its log names none. DIR/ensemble.json is rewritten.
CollectSummary collect_members(io::Ensemble& ensemble);

}  // namespace silosense::ensemble
