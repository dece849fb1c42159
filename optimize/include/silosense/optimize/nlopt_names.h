#pragma once
// NLopt's algorithms and result codes by name, for every module that runs an NLopt search (the
// layout search here, the parameter fit in calibrate/), so that one name means one algorithm and
// a termination reads the same everywhere. The codes are NLopt's own enumerator values (of
// nlopt::algorithm and nlopt::result) as int, so this header does not pull in <nlopt.hpp>; a
// caller that links NLopt converts with static_cast<nlopt::algorithm>(code).
#include <string>
#include <string_view>
#include <vector>

namespace silosense::optimize {

// The algorithms offered by name: bobyqa, cobyla, neldermead (local, derivative-free) and
// direct-l, crs2, isres, mlsl (global; mlsl on a low-discrepancy sequence).
const std::vector<std::string>& nlopt_algorithm_names();

// NLopt's code of a named algorithm; throws io::InputError listing the valid names.
int nlopt_algorithm_code(std::string_view name);

// What an NLopt result code means, in words: "success", "xtol reached", "maxeval reached",
// "roundoff limited", "stopped by callback", ... ("nlopt code N" for any other).
std::string nlopt_result_name(int code);

}  // namespace silosense::optimize
