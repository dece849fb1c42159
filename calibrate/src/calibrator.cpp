#include "silosense/calibrate/calibrator.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <limits>
#include <nlopt.hpp>
#include <sstream>

#include "silosense/io/errors.h"
#include "silosense/optimize/nlopt_names.h"

namespace silosense::calibrate {
namespace {

struct Search {
  const CalibrationSpec& spec;
  const std::vector<Evaluation>& previous;
  const Evaluator& evaluate;
  const std::function<void(const Evaluation&)>& on_new;
  CalibrationResult result;

  std::vector<double> to_parameters(const double* u) const {
    std::vector<double> p;
    for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
      const auto& q = spec.parameters[k];
      p.push_back(q.min + std::clamp(u[k], 0.0, 1.0) * (q.max - q.min));
    }
    return p;
  }

  double operator()(const double* u) {
    const int index = static_cast<int>(result.evaluations.size());
    const auto p = to_parameters(u);
    Evaluation e;
    if (static_cast<std::size_t>(index) < previous.size()) {
      e = previous[static_cast<std::size_t>(index)];
      for (std::size_t k = 0; k < p.size(); ++k)
        if (std::abs(e.parameters[k] - p[k]) >
            1e-9 * (spec.parameters[k].max - spec.parameters[k].min))
          throw io::InputError(fmt::format(
              "the log's evaluation {} has {} = {:.17g} but the search now asks for {:.17g}: the "
              "log was written with other settings (parameters, bounds, algorithm or start); "
              "calibrate into a new folder, or delete the log to start over",
              index, spec.parameters[k].name, e.parameters[k], p[k]));
      ++result.replayed;
    } else {
      e = evaluate(index, p);
      e.index = index;
      e.parameters = p;
      if (on_new) on_new(e);
    }
    result.evaluations.push_back(e);
    if (result.best < 0 ||
        e.misfit < result.evaluations[static_cast<std::size_t>(result.best)].misfit)
      result.best = index;
    return e.misfit;
  }

  // NLopt turns exceptions from the objective into "nlopt failure"; keep ours and stop it.
  std::exception_ptr error;
  static double thunk(unsigned, const double* x, double*, void* data) {
    auto& search = *static_cast<Search*>(data);
    try {
      return search(x);
    } catch (...) {
      search.error = std::current_exception();
      throw nlopt::forced_stop();
    }
  }
};

}  // namespace

CalibrationResult run_calibration(const CalibrationSpec& spec,
                                  const std::vector<Evaluation>& previous,
                                  const Evaluator& evaluate,
                                  const std::function<void(const Evaluation&)>& on_new) {
  const auto n = static_cast<unsigned>(spec.parameters.size());
  Search search{spec, previous, evaluate, on_new, {}, nullptr};
  std::vector<double> u(n);
  for (unsigned k = 0; k < n; ++k) {
    const auto& q = spec.parameters[k];
    u[k] = (q.start - q.min) / (q.max - q.min);
  }
  nlopt::opt opt(static_cast<nlopt::algorithm>(optimize::nlopt_algorithm_code(spec.algorithm)), n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  // BOBYQA moves a start that lies closer than its initial step to a bound; a smaller step keeps
  // the first evaluation at the user's start (down to 2 % of the range).
  double step = spec.initial_step;
  for (double uk : u)
    if (uk > 0.0 && uk < 1.0) step = std::min(step, std::max(0.02, std::min(uk, 1.0 - uk)));
  opt.set_initial_step(std::vector<double>(n, step));
  opt.set_xtol_abs(spec.xtol);
  opt.set_maxeval(spec.max_evaluations);
  opt.set_min_objective(&Search::thunk, &search);
  double f = 0.0;
  try {
    search.result.termination = optimize::nlopt_result_name(opt.optimize(u, f));
  } catch (const nlopt::roundoff_limited&) {
    search.result.termination = optimize::nlopt_result_name(nlopt::ROUNDOFF_LIMITED);
  } catch (const nlopt::forced_stop&) {  // the objective threw: rethrown below
    search.result.termination = optimize::nlopt_result_name(nlopt::FORCED_STOP);
  } catch (const std::invalid_argument& e) {
    throw io::InputError(
        fmt::format("NLopt rejected the settings ({}): check algorithm, bounds "
                    "and initial_step",
                    e.what()));
  }
  if (search.error) std::rethrow_exception(search.error);
  return search.result;
}

std::string log_header(const CalibrationSpec& spec) {
  std::string h = "index";
  for (const auto& p : spec.parameters) h += "," + p.name;
  // With seeds the column names them, so a resume with other seeds is refused by the header.
  std::string measured = "measured";
  if (!spec.seeds.empty())
    measured += "_mean_of_seeds_" + fmt::format("{}", fmt::join(spec.seeds, "_"));
  return h + "," + measured + ",misfit,wall_time_s,status\n";
}

std::string log_row(const Evaluation& e) {
  std::string row = fmt::format("{}", e.index);
  for (double p : e.parameters) row += fmt::format(",{:.17g}", p);
  std::string status = e.status;
  for (char& c : status)
    if (c == ',' || c == '\n' || c == '"') c = ';';
  return row +
         fmt::format(",{:.17g},{:.17g},{:.3f},{}\n", e.measured, e.misfit, e.wall_time_s, status);
}

std::vector<Evaluation> read_log(const std::string& path, const CalibrationSpec& spec) {
  std::ifstream is(path);
  if (!is) throw io::InputError(fmt::format("{}: cannot open the evaluation log to resume", path));
  std::string line;
  std::getline(is, line);
  if (line + "\n" != log_header(spec))
    throw io::InputError(
        fmt::format("{}: header \"{}\" does not match this calibration's "
                    "parameters (expected \"{}\"); calibrate into a new folder",
                    path, line, log_header(spec).substr(0, log_header(spec).size() - 1)));
  std::vector<Evaluation> out;
  int n = 1;
  while (std::getline(is, line)) {
    ++n;
    if (line.empty()) continue;
    std::vector<std::string> cells(1);
    for (char c : line) {
      if (c == ',')
        cells.emplace_back();
      else
        cells.back() += c;
    }
    const std::size_t k = spec.parameters.size();
    Evaluation e;
    bool ok = cells.size() == k + 5;
    try {
      if (ok) {
        e.index = std::stoi(cells[0]);
        for (std::size_t j = 0; j < k; ++j) e.parameters.push_back(std::stod(cells[1 + j]));
        e.measured = std::stod(cells[k + 1]);
        e.misfit = std::stod(cells[k + 2]);
        e.wall_time_s = std::stod(cells[k + 3]);
        e.status = cells[k + 4];
      }
    } catch (const std::exception&) {
      ok = false;
    }
    // A row cut short by an interruption ends the replay; the evaluation is run again.
    if (!ok || e.index != static_cast<int>(out.size())) break;
    out.push_back(e);
  }
  return out;
}

}  // namespace silosense::calibrate
