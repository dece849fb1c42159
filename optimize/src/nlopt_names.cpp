#include "silosense/optimize/nlopt_names.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlopt.hpp>

#include "silosense/io/errors.h"

namespace silosense::optimize {
namespace {

struct NamedAlgorithm {
  const char* name;
  nlopt::algorithm algorithm;
};
constexpr NamedAlgorithm kAlgorithms[] = {
    {"bobyqa", nlopt::LN_BOBYQA},         {"cobyla", nlopt::LN_COBYLA},
    {"neldermead", nlopt::LN_NELDERMEAD}, {"direct-l", nlopt::GN_DIRECT_L},
    {"crs2", nlopt::GN_CRS2_LM},          {"isres", nlopt::GN_ISRES},
    {"mlsl", nlopt::G_MLSL_LDS}};

}  // namespace

const std::vector<std::string>& nlopt_algorithm_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const NamedAlgorithm& a : kAlgorithms) v.emplace_back(a.name);
    return v;
  }();
  return names;
}

int nlopt_algorithm_code(std::string_view name) {
  for (const NamedAlgorithm& a : kAlgorithms) {
    if (name == a.name) return static_cast<int>(a.algorithm);
  }
  throw io::InputError(fmt::format("unknown NLopt algorithm '{}'; valid: {}", name,
                                   fmt::join(nlopt_algorithm_names(), ", ")));
}

std::string nlopt_result_name(int code) {
  switch (static_cast<nlopt::result>(code)) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "maxeval reached";
    case nlopt::MAXTIME_REACHED:
      return "maxtime reached";
    case nlopt::ROUNDOFF_LIMITED:
      return "roundoff limited";
    case nlopt::FORCED_STOP:
      return "stopped by callback";
    default:
      return fmt::format("nlopt code {}", code);
  }
}

}  // namespace silosense::optimize
