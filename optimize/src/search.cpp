#include "silosense/optimize/search.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numbers>

#include "silosense/optimize/heuristics.h"
#include "silosense/optimize/nlopt_names.h"

namespace silosense::optimize {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kCallbackEvery = 100;

struct NamedGlobal {
  const char* name;
  GlobalAlgorithm algorithm;
};
constexpr NamedGlobal kGlobals[] = {{"direct-l", GlobalAlgorithm::kDirectL},
                                    {"crs2", GlobalAlgorithm::kCrs2},
                                    {"isres", GlobalAlgorithm::kIsres},
                                    {"mlsl", GlobalAlgorithm::kMlsl},
                                    {"none", GlobalAlgorithm::kNone}};
struct NamedLocal {
  const char* name;
  LocalAlgorithm algorithm;
};
constexpr NamedLocal kLocals[] = {{"bobyqa", LocalAlgorithm::kBobyqa},
                                  {"cobyla", LocalAlgorithm::kCobyla},
                                  {"none", LocalAlgorithm::kNone}};

// The local algorithm as NLopt's; MLSL needs one even when the local phase is "none".
nlopt::algorithm local_nlopt(LocalAlgorithm a) {
  const std::string name = a == LocalAlgorithm::kNone ? "bobyqa" : algorithm_name(a);
  return static_cast<nlopt::algorithm>(nlopt_algorithm_code(name));
}

// Maps the search vector to a layout: per sensor u = r / r_max in [0, 1] and theta; sensor 0's
// theta is omitted (fixed at 0) for an axisymmetric set and bounded to [0, 2 pi / n) for an
// n-fold symmetric one.
class Problem {
 public:
  Problem(const Objective& objective, const SearchOptions& options, int k)
      : objective_(objective),
        options_(options),
        k_(k),
        r_max_(objective.silo_radius_m() - options.constraints.wall_clearance_m),
        fixed_(options.rotational_symmetry == 0),
        first_sector_(options.rotational_symmetry >= 2 ? kTwoPi / options.rotational_symmetry
                                                       : kTwoPi) {}

  unsigned dims() const { return static_cast<unsigned>(2 * k_ - (fixed_ ? 1 : 0)); }

  Layout layout(const double* x) const {
    Layout l;
    l.name = fmt::format("optimized-k{}", k_);
    l.silo_radius_m = objective_.silo_radius_m();
    l.sensor_model = options_.sensor_model;
    int p = 0;
    for (int i = 0; i < k_; ++i) {
      const double u = std::clamp(x[p++], 0.0, 1.0);
      double theta = (i == 0 && fixed_) ? 0.0 : x[p++];
      // Sensor 0 stays in the first sector of an n-fold symmetric set; the others wrap freely.
      theta = std::fmod(theta, i == 0 ? first_sector_ : kTwoPi);
      if (theta < 0.0) theta += i == 0 ? first_sector_ : kTwoPi;
      l.sensors.push_back({u * r_max_, theta});
    }
    return l;
  }

  std::vector<double> encode(const Layout& l) const {
    std::vector<double> x;
    // Turn the layout (a symmetry of the set) so that sensor 0 lies in the searched sector.
    const double t0 = l.sensors[0].theta_rad;
    const double turn = fixed_ ? t0 : t0 - first_sector_ * std::floor(t0 / first_sector_);
    const double shift = fixed_ ? t0 : t0 - turn;
    for (int i = 0; i < k_; ++i) {
      const SensorPosition& s = l.sensors[static_cast<std::size_t>(i)];
      x.push_back(std::clamp(s.r_m / r_max_, 0.0, 1.0));
      if (i > 0 || !fixed_) x.push_back(s.theta_rad - shift);
    }
    return x;
  }

  double operator()(const double* x) {
    const Layout l = layout(x);
    const double f =
        objective_.value(l) + options_.penalty_per_m * options_.constraints.violation_m(l);
    ++evaluations_;
    const double penalised = std::isfinite(f) ? f : std::numeric_limits<double>::max();
    if (penalised < best_value_) {
      best_value_ = penalised;
      best_x_.assign(x, x + dims());
    }
    if (penalised < run_best_value_) {
      run_best_value_ = penalised;
      run_best_x_.assign(x, x + dims());
    }
    if (options_.callback && evaluations_ % kCallbackEvery == 0) {
      stop_ = stop_ || !options_.callback({k_, phase_, evaluations_, best_value_});
    }
    return penalised;
  }

  static double thunk(unsigned, const double* x, double*, void* data) {
    Problem& p = *static_cast<Problem*>(data);
    if (p.stop_) throw nlopt::forced_stop();
    return p(x);
  }

  // Runs one NLopt phase from x; keeps the best point seen in any phase.
  std::string run(nlopt::opt& opt, std::vector<double> x) {
    opt.set_min_objective(&Problem::thunk, this);
    run_best_value_ = std::numeric_limits<double>::infinity();
    run_best_x_.clear();
    double f = 0.0;
    try {
      return nlopt_result_name(opt.optimize(x, f));
    } catch (const nlopt::forced_stop&) {
      return nlopt_result_name(nlopt::FORCED_STOP);
    } catch (const nlopt::roundoff_limited&) {
      return nlopt_result_name(nlopt::ROUNDOFF_LIMITED);
    }
  }

  void set_bounds(nlopt::opt& opt, bool wide_angles) const {
    std::vector<double> lo, hi;
    for (int i = 0; i < k_; ++i) {
      lo.push_back(0.0), hi.push_back(1.0);
      if (i > 0 || !fixed_) {
        // The local phase may walk across theta = 0; the mapping wraps angles.
        const double sector = i == 0 ? first_sector_ : kTwoPi;
        lo.push_back(wide_angles ? -2.0 * sector : 0.0);
        hi.push_back(wide_angles ? 2.0 * sector : sector);
      }
    }
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
  }

  std::string phase_;
  bool stop_ = false;
  int evaluations_ = 0;
  double best_value_ = std::numeric_limits<double>::infinity();
  std::vector<double> best_x_;
  double run_best_value_ = std::numeric_limits<double>::infinity();
  std::vector<double> run_best_x_;  // best of the last run() only

 private:
  const Objective& objective_;
  const SearchOptions& options_;
  int k_;
  double r_max_;
  bool fixed_;
  double first_sector_;
};

std::vector<Layout> heuristic_starts(double radius, int k) {
  std::vector<Layout> out;
  out.push_back(ring_layout(radius, k, kOneSixthDRadiusFraction));
  if (k == 1) out.push_back(center_point(radius));
  if (k >= 2) {
    // One sensor at the centre and the rest on the 1/6 D ring.
    Layout l = ring_layout(radius, k - 1, kOneSixthDRadiusFraction);
    l.sensors.insert(l.sensors.begin(), SensorPosition{0.0, 0.0});
    out.push_back(l);
  }
  return out;
}

}  // namespace

std::string algorithm_name(GlobalAlgorithm a) {
  for (const NamedGlobal& n : kGlobals) {
    if (n.algorithm == a) return n.name;
  }
  return "unknown";
}

std::string algorithm_name(LocalAlgorithm a) {
  for (const NamedLocal& n : kLocals) {
    if (n.algorithm == a) return n.name;
  }
  return "unknown";
}

GlobalAlgorithm parse_global_algorithm(const std::string& name) {
  for (const NamedGlobal& n : kGlobals) {
    if (name == n.name) return n.algorithm;
  }
  throw io::InputError(
      fmt::format("unknown global algorithm '{}'; valid: direct-l, crs2, isres, mlsl, none", name));
}

LocalAlgorithm parse_local_algorithm(const std::string& name) {
  for (const NamedLocal& n : kLocals) {
    if (name == n.name) return n.algorithm;
  }
  throw io::InputError(
      fmt::format("unknown local algorithm '{}'; valid: bobyqa, cobyla, none", name));
}

int max_feasible_sensors(double silo_radius_m, const MountConstraints& constraints) {
  if (!(constraints.min_spacing_m > 0.0)) return std::numeric_limits<int>::max();
  // Disks of radius s/2 about the sensors are disjoint and lie within radius rho + s/2.
  const double rho = silo_radius_m - constraints.wall_clearance_m;
  const double ratio = (rho + 0.5 * constraints.min_spacing_m) / (0.5 * constraints.min_spacing_m);
  return static_cast<int>(std::floor(ratio * ratio + 1e-9));
}

io::Problems SearchOptions::check(double silo_radius_m, const std::string& where) const {
  io::Problems p = constraints.check(silo_radius_m, where);
  if (min_sensors < 1)
    p.add(fmt::format("{}: min_sensors = {} must be at least 1", where, min_sensors));
  if (max_sensors < min_sensors) {
    p.add(fmt::format("{}: max_sensors = {} must be >= min_sensors = {}", where, max_sensors,
                      min_sensors));
  }
  if (global == GlobalAlgorithm::kNone && local == LocalAlgorithm::kNone) {
    p.add(
        fmt::format("{}: global and local algorithm are both 'none'; nothing would search", where));
  }
  if (global_restarts < 1) {
    p.add(fmt::format("{}: global_restarts = {} must be at least 1", where, global_restarts));
  }
  if (global_evaluations_per_dim < 1) {
    p.add(fmt::format("{}: global_evaluations_per_dim = {} must be at least 1", where,
                      global_evaluations_per_dim));
  }
  if (local_evaluations < 1) {
    p.add(fmt::format("{}: local_evaluations = {} must be at least 1", where, local_evaluations));
  }
  if (rotational_symmetry < 0) {
    p.add(
        fmt::format("{}: rotational_symmetry = {} must be 0 (axisymmetric), 1 (none) or the "
                    "number n of evenly spaced gate angles",
                    where, rotational_symmetry));
  }
  if (random_starts < 0)
    p.add(fmt::format("{}: random_starts = {} must be >= 0", where, random_starts));
  if (!(tolerance > 0.0)) p.add(fmt::format("{}: tolerance = {} must be > 0", where, tolerance));
  if (!(penalty_per_m > 0.0))
    p.add(fmt::format("{}: penalty_per_m = {} must be > 0", where, penalty_per_m));
  if (p.empty()) {
    const int fit = max_feasible_sensors(silo_radius_m, constraints);
    if (max_sensors > fit) {
      p.add(
          fmt::format("{}: {} sensors cannot keep min_spacing_m = {} m within r <= {} m (at most "
                      "{} fit); lower --sensors or the spacing",
                      where, max_sensors, constraints.min_spacing_m,
                      silo_radius_m - constraints.wall_clearance_m, fit));
    }
  }
  return p;
}

bool SearchOptions::is_valid(double silo_radius_m, std::string* why) const {
  const io::Problems p = check(silo_radius_m, "search options");
  if (why != nullptr) *why = fmt::format("{}", fmt::join(p.lines(), "\n"));
  return p.empty();
}

std::string SearchSummary::brief_report() const {
  std::vector<std::string> where;
  for (const SensorPosition& s : best.sensors) {
    where.push_back(fmt::format("(r/R {:.3f}, {:.1f} deg)", s.r_over_radius(best.silo_radius_m),
                                s.theta_rad * 180.0 / std::numbers::pi));
  }
  return fmt::format("k={}: objective {:.4f} %{}, {} | {} evaluations, {:.2f} s, {}+{}: {}",
                     sensors, 100.0 * value, feasible ? "" : " (INFEASIBLE)", fmt::join(where, " "),
                     evaluations, wall_time_s, global_algorithm, local_algorithm, termination);
}

SearchSummary search_layout(const Objective& objective, int sensors, const SearchOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  SearchOptions one = options;
  one.min_sensors = one.max_sensors = sensors;
  one.check(objective.silo_radius_m(), "search options").throw_if_any();

  Problem problem(objective, options, sensors);
  const unsigned n = problem.dims();
  SearchSummary summary;
  summary.sensors = sensors;
  summary.global_algorithm = algorithm_name(options.global);
  summary.local_algorithm = algorithm_name(options.local);
  std::vector<std::vector<double>> starts;
  if (options.global != GlobalAlgorithm::kNone) {
    const auto algo =
        static_cast<nlopt::algorithm>(nlopt_algorithm_code(algorithm_name(options.global)));
    // DIRECT-L and MLSL on a low-discrepancy sequence are deterministic: one run is enough.
    const bool stochastic = algo == nlopt::GN_CRS2_LM || algo == nlopt::GN_ISRES;
    const int runs = stochastic ? options.global_restarts : 1;
    problem.phase_ = "global";
    for (int run = 0; run < runs && !problem.stop_; ++run) {
      // NLopt's stochastic algorithms draw from one process-wide generator: seed every run.
      nlopt::srand(options.seed * 1000003UL + static_cast<unsigned long>(sensors) * 101UL +
                   static_cast<unsigned long>(run));
      nlopt::opt opt(algo, n);
      problem.set_bounds(opt, false);
      opt.set_maxeval(options.global_evaluations_per_dim * static_cast<int>(n));
      nlopt::opt inner(local_nlopt(options.local), n);  // MLSL's local searches
      if (algo == nlopt::G_MLSL_LDS) {
        inner.set_xtol_rel(options.tolerance);
        inner.set_maxeval(options.local_evaluations);
        opt.set_local_optimizer(inner);
      }
      const double before = problem.best_value_;
      const std::string why = problem.run(opt, std::vector<double>(n, 0.5));
      if (problem.best_value_ < before || summary.termination.empty()) summary.termination = why;
      if (!problem.run_best_x_.empty()) starts.push_back(problem.run_best_x_);
    }
  }

  if (options.local != LocalAlgorithm::kNone && !problem.stop_) {
    if (options.start_from_heuristics) {
      for (const Layout& l : heuristic_starts(objective.silo_radius_m(), sensors)) {
        starts.push_back(problem.encode(l));
      }
    }
    for (const Layout& l : random_layouts(objective.silo_radius_m(), sensors, options.random_starts,
                                          options.seed * 7919 + static_cast<unsigned>(sensors),
                                          options.constraints)) {
      starts.push_back(problem.encode(l));
    }
    if (starts.empty()) starts.push_back(std::vector<double>(n, 0.5));
    problem.phase_ = "local";
    for (const std::vector<double>& x : starts) {
      if (problem.stop_) break;
      nlopt::opt opt(local_nlopt(options.local), n);
      problem.set_bounds(opt, true);
      opt.set_xtol_rel(options.tolerance);
      opt.set_ftol_abs(1e-12);
      opt.set_maxeval(options.local_evaluations);
      std::vector<double> step;
      for (unsigned d = 0; d < n; ++d) step.push_back(0.05);
      opt.set_initial_step(step);
      const double before = problem.best_value_;
      const std::string why = problem.run(opt, x);
      if (problem.best_value_ < before || summary.termination.empty()) summary.termination = why;
    }
  }
  if (problem.stop_) summary.termination = "stopped by callback";

  if (problem.best_x_.empty()) problem.best_x_.assign(n, 0.5);  // stopped before any evaluation
  summary.best = problem.layout(problem.best_x_.data());
  summary.violation_m = options.constraints.violation_m(summary.best);
  summary.feasible = summary.violation_m <= 1e-12;
  summary.training = objective.evaluate(summary.best);
  summary.value = summary.training.value;
  summary.evaluations = problem.evaluations_;
  summary.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (options.callback)
    options.callback({sensors, "done", problem.evaluations_, problem.best_value_});
  return summary;
}

std::vector<SearchSummary> search_pareto(const Objective& objective, const SearchOptions& options) {
  options.check(objective.silo_radius_m(), "search options").throw_if_any();
  std::vector<SearchSummary> front;
  for (int k = options.min_sensors; k <= options.max_sensors; ++k) {
    front.push_back(search_layout(objective, k, options));
  }
  return front;
}

}  // namespace silosense::optimize
