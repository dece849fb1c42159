#include "silosense/ensemble/collect.h"

#include <fmt/format.h>

#include <filesystem>

#include "silosense/ensemble/member_commands.h"

namespace silosense::ensemble {
namespace fs = std::filesystem;

CollectSummary collect_members(io::Ensemble& e) {
  CollectSummary s;
  s.members = static_cast<int>(e.members.size());
  for (auto& m : e.members) {
    if (fs::exists(e.path_of(m.run)) && fs::exists(e.path_of(m.surface))) {
      m.status = io::MemberStatus::kDone;
      m.error.clear();
      ++s.done;
      continue;
    }
    const std::string err = last_error_in_log(e.path_of(m.log));
    if (err.empty()) {
      m.status = io::MemberStatus::kPending;
      m.error.clear();
      s.missing.push_back(fmt::format("{}: not run (no {})", m.name, m.surface));
    } else {
      m.status = io::MemberStatus::kFailed;
      m.error = fmt::format("{} (log: {})", err, m.log);
      s.missing.push_back(fmt::format("{}: {}", m.name, m.error));
    }
  }
  io::write_ensemble_file(e.directory, e);
  return s;
}

}  // namespace silosense::ensemble
