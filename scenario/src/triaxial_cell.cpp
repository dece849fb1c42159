// The triaxial cell: servo-controlled consolidation and strain-controlled loading (thesis
// appendix C, after Itasca's PFC3D triaxial example: get_ss, get_gain, servo, accel_platens).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>

#include "silosense/dem/engine.h"
#include "silosense/scenario/triaxial.h"

namespace silosense::scenario {
namespace {

// The cell's walls, by name: the platens are planes, the lateral wall a cylinder.
constexpr const char* kBottom = "bottom";
constexpr const char* kTop = "top";
constexpr const char* kLateral = "lateral";
constexpr double kPi = std::numbers::pi;

// Strain of a length from its reference, compression positive (thesis eq. in 6.8.3).
double strain(double length, double length0) {
  return -(length - length0) / (0.5 * (length0 + length));
}

class Cell {
 public:
  Cell(dem::Engine& e, const TriaxialLoading& l, double contact_stiffness)
      : e_(e),
        l_(l),
        k_(contact_stiffness),
        bottom_(e.wall(kBottom)),
        top_(e.wall(kTop)),
        lateral_(e.wall(kLateral)) {}

  double length() const { return e_.wall_point(top_).z() - e_.wall_point(bottom_).z(); }
  double radius() const { return e_.wall_radius(lateral_); }
  double axial_stress() const {
    const double r = radius();
    return 0.5 * (e_.wall_force(top_).z() - e_.wall_force(bottom_).z()) / (kPi * r * r);
  }
  double radial_stress() const {
    return e_.wall_radial_force(lateral_) / (2.0 * kPi * radius() * length());
  }

  // v = G (sigma - sigma_c) with G = alpha A / (sum of contact stiffnesses x dt): one step
  // corrects the fraction alpha of the error (PFC's get_gain). No contact: close in.
  double servo_speed(double stress, double area, double contacts) const {
    const double target = l_.confining_stress_pa;
    const double vmax = l_.servo_max_speed_m_s;
    double v = 0.0;
    if (contacts > 0.0)
      v = l_.servo_gain * area / (contacts * k_ * e_.time_step_s()) * (stress - target);
    else if (target > 0.0)
      v = -vmax;
    return std::clamp(v, -vmax, vmax);
  }

  void servo_lateral() {
    const double r = radius();
    const double v = servo_speed(radial_stress(), 2.0 * kPi * r * length(),
                                 static_cast<double>(e_.wall_contact_count(lateral_)));
    e_.set_wall_radial_velocity(lateral_, v);
  }

  void servo_axial() {
    const double r = radius();
    const double per_platen =
        0.5 * static_cast<double>(e_.wall_contact_count(top_) + e_.wall_contact_count(bottom_));
    const double v = servo_speed(axial_stress(), kPi * r * r, per_platen);
    set_platens(v);
  }

  // Top platen at +v (up), bottom at -v.
  void set_platens(double v) {
    e_.set_wall_velocity(top_, dem::Vec3(0.0, 0.0, v));
    e_.set_wall_velocity(bottom_, dem::Vec3(0.0, 0.0, -v));
  }

 private:
  dem::Engine& e_;
  const TriaxialLoading& l_;
  double k_;
  dem::WallId bottom_, top_, lateral_;
};

// The wall called `name` in `spec` (const or not), or nullptr.
template <class Spec>
auto* named_wall(Spec& spec, std::string_view name) {
  decltype(&spec.walls.front()) found = nullptr;
  for (auto& w : spec.walls)
    if (w.name == name) found = &w;
  return found;
}

void check_cell(const dem::SystemSpec& spec, io::Problems& problems) {
  if (spec.walls.size() != 3)
    problems.add(
        fmt::format("triaxial cell: {} walls given; need three: \"bottom\" and \"top\" "
                    "platens and the \"lateral\" cylinder",
                    spec.walls.size()));
  const dem::WallSpec* bottom = named_wall(spec, kBottom);
  const dem::WallSpec* top = named_wall(spec, kTop);
  const dem::WallSpec* lateral = named_wall(spec, kLateral);
  const auto* b = bottom ? std::get_if<dem::PlaneWall>(&bottom->geometry) : nullptr;
  const auto* t = top ? std::get_if<dem::PlaneWall>(&top->geometry) : nullptr;
  if (!b || !(b->normal.normalized() - dem::Vec3::UnitZ()).isZero(1e-12))
    problems.add("triaxial cell: wall \"bottom\" must be a plane with normal +z (bottom platen)");
  if (!t || !(t->normal.normalized() + dem::Vec3::UnitZ()).isZero(1e-12))
    problems.add("triaxial cell: wall \"top\" must be a plane with normal -z (top platen)");
  if (!lateral || !std::holds_alternative<dem::CylinderWall>(lateral->geometry))
    problems.add("triaxial cell: wall \"lateral\" must be a cylinder (lateral wall)");
  if (spec.particles.empty()) problems.add("triaxial cell: no particles");
  for (const auto& p : spec.particles)
    if (p.material != spec.particles.front().material) {
      problems.add(
          "triaxial cell: all particles must share one material (the servo gain uses "
          "its stiffness)");
      break;
    }
}

const dem::Material* material_named(const dem::SystemSpec& spec, const std::string& name) {
  for (const auto& m : spec.materials)
    if (m.name == name) return &m;
  return nullptr;
}

struct SegmentFit {
  double modulus = 0.0;
  double dilatancy = 0.0;  // d eps_v / d eps_a
  bool ok = false;
};

// Slopes over the samples of one segment with axial strain in [from, to]; with skip_transient
// its first 10 % are dropped (the reversal transient of an unloading or reload segment).
SegmentFit fit_samples(const std::vector<TriaxialSample>& samples, int segment, double from,
                       double to, bool skip_transient) {
  std::vector<double> ea, sd, ev;
  for (const auto& s : samples)
    if (s.segment == segment && s.axial_strain >= from && s.axial_strain <= to) {
      ea.push_back(s.axial_strain);
      sd.push_back(s.deviatoric_stress_pa());
      ev.push_back(s.volumetric_strain);
    }
  const std::size_t drop = skip_transient ? ea.size() / 10 : 0;
  if (ea.size() - drop < 5) return {};
  const auto first = static_cast<std::ptrdiff_t>(drop);
  ea.erase(ea.begin(), ea.begin() + first);
  sd.erase(sd.begin(), sd.begin() + first);
  ev.erase(ev.begin(), ev.begin() + first);
  return {fitted_slope(ea, sd), fitted_slope(ea, ev), true};
}

// Both servos until the 100-step mean stresses are within tolerance (PFC's iterate).
template <class Report>
bool consolidate(dem::Engine& e, Cell& cell, const TriaxialLoading& l, TriaxialResult& r,
                 const Report& report) {
  const double sc = l.confining_stress_pa;
  const int check_every = 100;
  const double t0 = e.time_s();
  while (e.time_s() - t0 < l.consolidation_max_time_s) {
    double sa = 0.0, sr = 0.0;
    for (int k = 0; k < check_every; ++k) {
      cell.servo_lateral();
      cell.servo_axial();
      e.step();
      sa += cell.axial_stress();
      sr += cell.radial_stress();
    }
    r.axial_stress_consolidated_pa = sa / check_every;
    r.radial_stress_consolidated_pa = sr / check_every;
    if (std::abs(r.axial_stress_consolidated_pa - sc) <= l.stress_tolerance * sc &&
        std::abs(r.radial_stress_consolidated_pa - sc) <= l.stress_tolerance * sc)
      return true;
    report("consolidate", (e.time_s() - t0) / l.consolidation_max_time_s);
  }
  return false;
}

// `spec` with the particles and wall positions of a running engine (contact history starts
// afresh; the second consolidation rebuilds it).
dem::SystemSpec continued(const dem::SystemSpec& spec, const dem::Engine& e) {
  dem::SystemSpec out = spec;
  const io::Frame f = e.frame();
  const std::string material = spec.particles.front().material;
  out.particles.resize(f.size());
  auto vec = [](const io::Vec3& v) { return dem::Vec3(v[0], v[1], v[2]); };
  for (std::size_t i = 0; i < f.size(); ++i) {
    out.particles[i].position = vec(f.position[i]);
    out.particles[i].velocity = vec(f.velocity[i]);
    out.particles[i].angular_velocity = vec(f.angular_velocity[i]);
    out.particles[i].radius = f.radius[i];
    out.particles[i].material = material;
    out.particles[i].id = f.id[i];
  }
  std::get<dem::PlaneWall>(named_wall(out, kBottom)->geometry).point =
      e.wall_point(e.wall(kBottom));
  std::get<dem::PlaneWall>(named_wall(out, kTop)->geometry).point = e.wall_point(e.wall(kTop));
  std::get<dem::CylinderWall>(named_wall(out, kLateral)->geometry).radius =
      e.wall_radius(e.wall(kLateral));
  return out;
}

}  // namespace

double fitted_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return 0.0;
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : 0.0;
}

TriaxialResult run_triaxial_cell(dem::SystemSpec spec, const TriaxialLoading& l,
                                 const TriaxialOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto wall_time = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  io::Problems problems;
  check_cell(spec, problems);
  problems.throw_if_any();
  const dem::Material* grain = material_named(spec, spec.particles.front().material);
  const dem::Material* wall = material_named(spec, named_wall(spec, kBottom)->material);
  if (!grain || !wall)
    throw io::InputError("triaxial cell: the grain or platen material is not defined");
  const double k_wall_contact = dem::series(grain->kn, wall->kn);

  spec.run.gravity = dem::Vec3::Zero();
  spec.run.local_damping = l.local_damping;
  // The walls do work on the sample; the energy guard's budget does not apply.
  spec.run.energy_growth_limit = std::numeric_limits<double>::infinity();
  TriaxialResult r;
  auto report = [&](const char* phase, double fraction) {
    if (options.progress) options.progress({phase, fraction, wall_time()});
  };
  // The thesis consolidates at one friction (0.2) and tests at another (10 in its elastic run):
  // a first engine consolidates, a second continues from its state with the test's friction.
  double first_time = 0.0;
  dem::Engine e = [&] {
    if (!l.consolidation_friction) return dem::Engine(spec);
    dem::SystemSpec first = spec;
    for (auto& m : first.materials)
      if (m.name == grain->name) m.friction = *l.consolidation_friction;
    dem::Engine e0(first);
    if (options.threads > 0) e0.set_threads(options.threads);
    Cell c0(e0, l, k_wall_contact);
    consolidate(e0, c0, l, r, report);
    first_time = e0.time_s();
    return dem::Engine(continued(spec, e0));
  }();
  if (options.threads > 0) e.set_threads(options.threads);
  Cell cell(e, l, k_wall_contact);
  r.particles = e.particle_count();
  r.time_step_s = e.time_step_s();
  r.consolidated = consolidate(e, cell, l, r, report);
  const double sc = l.confining_stress_pa;
  r.consolidation_time_s = first_time + e.time_s();
  cell.set_platens(0.0);
  // The thesis' bonded runs: contact bonds on the consolidated sample (linear_pfc+bond).
  r.bonds_formed = e.bond_touching_pairs();
  r.length0_m = cell.length();
  r.radius0_m = cell.radius();
  double solid = 0.0;
  for (double rad : e.particles().radius) solid += 4.0 / 3.0 * kPi * rad * rad * rad;
  r.sample_porosity = 1.0 - solid / (kPi * r.radius0_m * r.radius0_m * r.length0_m);

  // Loading: platens at 0.5 rate L0 each, ramped up over the first 5 % of each segment.
  const double speed = 0.5 * l.strain_rate_per_s * r.length0_m;
  double total_path = 0.0, previous = 0.0;
  for (double target : l.strain_path) {
    total_path += std::abs(target - previous);
    previous = target;
  }
  double done_path = 0.0;
  double ea = 0.0;
  for (std::size_t seg = 0; seg < l.strain_path.size(); ++seg) {
    const double target = l.strain_path[seg];
    const double dir = target > ea ? 1.0 : -1.0;
    const double from = ea;
    const double max_time = 3.0 * std::abs(target - from) / l.strain_rate_per_s + 0.01;
    const double t_seg = e.time_s();
    const auto ramp_steps = std::max<std::int64_t>(
        20, static_cast<std::int64_t>(0.05 * std::abs(target - from) / l.strain_rate_per_s /
                                      e.time_step_s()));
    std::int64_t n = 0;
    double sa = 0.0, sr = 0.0;
    int in_interval = 0;
    while ((target - ea) * dir > 0.0 && e.time_s() - t_seg < max_time) {
      const double ramp =
          std::min(1.0, static_cast<double>(n + 1) / static_cast<double>(ramp_steps));
      cell.set_platens(-dir * speed * ramp);
      cell.servo_lateral();
      e.step();
      ++n;
      sa += cell.axial_stress();
      sr += cell.radial_stress();
      ea = strain(cell.length(), r.length0_m);
      if (++in_interval == l.record_every_steps) {
        TriaxialSample s;
        s.time_s = first_time + e.time_s() - r.consolidation_time_s;
        s.segment = static_cast<int>(seg);
        s.axial_strain = ea;
        s.radial_strain = strain(cell.radius(), r.radius0_m);
        s.volumetric_strain = s.axial_strain + 2.0 * s.radial_strain;
        s.axial_stress_pa = sa / in_interval;
        s.radial_stress_pa = sr / in_interval;
        r.samples.push_back(s);
        sa = sr = 0.0;
        in_interval = 0;
        report("load", (done_path + std::abs(ea - from)) / total_path);
      }
    }
    done_path += std::abs(target - from);
  }
  cell.set_platens(0.0);
  e.set_wall_radial_velocity(e.wall(kLateral), 0.0);

  // Results.
  for (const auto& s : r.samples) {
    r.peak_deviatoric_stress_pa = std::max(r.peak_deviatoric_stress_pa, s.deviatoric_stress_pa());
    if (sc > 0.0)
      r.max_confining_error =
          std::max(r.max_confining_error, std::abs(s.radial_stress_pa - sc) / sc);
  }
  std::string fit_note = "no unloading segment in strain_path: E and nu not measured";
  for (std::size_t seg = 1; seg < l.strain_path.size(); ++seg) {
    if (!(l.strain_path[seg] < l.strain_path[seg - 1])) continue;
    const auto unload = fit_samples(r.samples, static_cast<int>(seg), -1e300, 1e300, true);
    if (unload.ok) {
      r.young_modulus_pa = unload.modulus;
      r.poisson_ratio = 0.5 * (1.0 - unload.dilatancy);
      fit_note = fmt::format("E = {:.4g} GPa, nu = {:.3f} from unloading segment {}",
                             1e-9 * r.young_modulus_pa, r.poisson_ratio, seg);
    }
    if (seg + 1 < l.strain_path.size() && l.strain_path[seg + 1] > l.strain_path[seg]) {
      const auto reload =
          fit_samples(r.samples, static_cast<int>(seg + 1), -1e300, l.strain_path[seg - 1], true);
      if (reload.ok) r.young_modulus_reload_pa = reload.modulus;
    }
    break;
  }
  const auto loading = fit_samples(r.samples, 0, l.loading_fit_from, l.loading_fit_to, false);
  if (loading.ok) {
    r.young_modulus_loading_pa = loading.modulus;
    r.poisson_ratio_loading = 0.5 * (1.0 - loading.dilatancy);
    fit_note += fmt::format("; loading {:.3g}-{:.3g} %: E = {:.4g} GPa, nu = {:.3f}",
                            100.0 * l.loading_fit_from, 100.0 * l.loading_fit_to,
                            1e-9 * r.young_modulus_loading_pa, r.poisson_ratio_loading);
  }
  r.bonds_intact = e.bonded_pair_count();
  if (r.bonds_formed > 0)
    fit_note += fmt::format("; {} contact bonds made after consolidation, {} intact at the end",
                            r.bonds_formed, r.bonds_intact);
  r.steps = e.step_index();
  r.wall_time_s = wall_time();
  r.message = fmt::format(
      "{} grains, {} at sigma_a = {:.4g} kPa, sigma_r = {:.4g} kPa after {:.3g} s (target {:.4g} "
      "kPa +/- {:.2g} %); {}; peak deviatoric stress {:.4g} kPa; confining stress within {:.3g} % "
      "during loading",
      r.particles,
      r.consolidated ? "consolidated" : "NOT consolidated (raise consolidation_max_time)",
      1e-3 * r.axial_stress_consolidated_pa, 1e-3 * r.radial_stress_consolidated_pa,
      r.consolidation_time_s, 1e-3 * sc, 100.0 * l.stress_tolerance, fit_note,
      1e-3 * r.peak_deviatoric_stress_pa, 100.0 * r.max_confining_error);
  return r;
}

}  // namespace silosense::scenario
