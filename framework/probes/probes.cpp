#include "probes/probes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "methods/sph/equation_of_state.hpp"
#include "plugin/registry.hpp"
#include "probes/analytic.hpp"
#include "scene/yaml_cursor.hpp"

namespace cf {
namespace {

// Checks a probe's keys and reads its values: numbers are quantities in the unit each read names
// ("0.5 s", "15 mm/s" or plain SI), with the scene's error style.
class ProbeArgs {
 public:
  ProbeArgs(const Scene& scene, const ProbeSpec& spec, std::vector<std::string> numbers, std::vector<std::string> words,
            std::vector<std::string> lists, std::vector<std::string> word_lists = {})
      : spec_(spec) {
    ctx_.file = scene.file;
    ctx_.overridden.insert(scene.overridden.begin(), scene.overridden.end());
    std::vector<std::string> all = numbers;
    all.insert(all.end(), words.begin(), words.end());
    all.insert(all.end(), lists.begin(), lists.end());
    all.insert(all.end(), word_lists.begin(), word_lists.end());
    // A number given with its unit is read as a word; it is checked when it is read.
    std::vector<std::string> scalars = words;
    scalars.insert(scalars.end(), numbers.begin(), numbers.end());
    auto check = [&](const auto& given, const std::vector<std::string>& allowed, const char* what) {
      for (const auto& [k, v] : given) {
        if (std::find(allowed.begin(), allowed.end(), k) != allowed.end()) continue;
        bool elsewhere = std::find(all.begin(), all.end(), k) != all.end();
        std::string near = nearest(k, all);
        throw InputError(where(k), elsewhere ? fmt::format("expected {} for '{}'", what, k)
                                             : fmt::format("unknown key '{}' of a {} probe{}; valid keys: type, name, {}", k,
                                                           spec.type, near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                                                           fmt::join(all, ", ")));
      }
    };
    check(spec.numbers, numbers, "a number");
    check(spec.words, scalars, "a word");
    check(spec.lists, lists, "a list of numbers");
    check(spec.word_lists, word_lists, "a list of words");
  }
  bool has(const std::string& k) const { return spec_.node[k].IsDefined(); }
  // A quantity in `unit` (its SI unit, "" for a pure number).
  double number(const std::string& k, const std::string& unit, std::optional<double> fallback = std::nullopt) const {
    if (!has(k)) {
      if (!fallback) throw InputError(where(k), fmt::format("a {} probe with this reference needs '{}'", spec_.type, k));
      return *fallback;
    }
    return cursor().child(k).quantity(unit, Range{});
  }
  std::string word(const std::string& k, const std::vector<std::string>& choices, const std::string& fallback) const {
    auto it = spec_.words.find(k);
    if (it == spec_.words.end()) return fallback;
    if (std::find(choices.begin(), choices.end(), it->second) == choices.end())
      throw InputError(where(k), fmt::format("'{}' is not one of {}", it->second, fmt::join(choices, ", ")));
    return it->second;
  }
  std::vector<double> list(const std::string& k, const std::string& unit) const {
    if (!spec_.lists.count(k)) return {};
    return cursor().child(k).list(unit, Range{});
  }
  const std::vector<std::string>& words(const std::string& k) const {
    auto it = spec_.word_lists.find(k);
    if (it == spec_.word_lists.end()) throw InputError(where(k), fmt::format("a {} probe needs '{}' (a list of names)", spec_.type, k));
    return it->second;
  }
  int axis(const std::string& k, int fallback, int dim) const {
    std::string w = word(k, dim == 3 ? std::vector<std::string>{"x", "y", "z"} : std::vector<std::string>{"x", "y"},
                         std::string(1, static_cast<char>('x' + fallback)));
    return w[0] - 'x';
  }

  // Where key `k` is written; for a key the probe lacks, the probe itself.
  SourceLocation where(const std::string& k) const {
    if (auto it = spec_.key_where.find(k); it != spec_.key_where.end()) return it->second;
    SourceLocation l = spec_.where;
    l.key_path += "." + k;
    return l;
  }

 private:
  YamlCursor cursor() const { return YamlCursor(spec_.node, spec_.key_path, &ctx_); }
  const ProbeSpec& spec_;
  YamlContext ctx_;
};

// Farthest fluid particle along an axis: the surge front of a dam break, the L-flow front.
class FrontProbe final : public Probe {
 public:
  FrontProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), dx_(s.sph.spacing) {
    ProbeArgs a(s, spec, {"origin", "column_width", "viscosity", "density", "fit_after", "stop_speed", "stop_window", "stop_after", "print_interval"},
                {"axis", "reference"}, {});
    name_ = spec.name;
    // "-x" measures against the axis: the front of a spread on the far side of its centre.
    std::vector<std::string> axes = {"x", "y", "-x", "-y"};
    if (dim_ == 3) axes.insert(axes.end(), {"z", "-z"});
    const std::string axis = a.word("axis", axes, "x");
    sign_ = axis[0] == '-' ? -1 : 1;
    axis_ = axis.back() - 'x';
    origin_ = a.number("origin", "m", 0.0);
    stop_speed_ = a.number("stop_speed", "m/s", 0.0);
    stop_window_ = a.number("stop_window", "s", 0.5);
    stop_after_ = a.number("stop_after", "s", 0.0);
    print_interval_ = a.number("print_interval", "s", 0.0);
    if (stop_speed_ < 0) throw InputError(a.where("stop_speed"), fmt::format("stop_speed must be >= 0 m/s (0: never stop), got {:g}", stop_speed_));
    if (stop_window_ <= 0) throw InputError(a.where("stop_window"), fmt::format("stop_window must be > 0 s, got {:g}", stop_window_));
    if (stop_after_ < 0) throw InputError(a.where("stop_after"), fmt::format("stop_after must be >= 0 s, got {:g}", stop_after_));
    if (print_interval_ < 0) throw InputError(a.where("print_interval"), fmt::format("print_interval must be >= 0 s (0: no lines), got {:g}", print_interval_));
    const std::string ref = a.word("reference", {"none", "martin_moyce", "huppert"}, "none");
    reference_ = ref == "martin_moyce" ? Reference::martin_moyce : ref == "huppert" ? Reference::huppert : Reference::none;
    if (reference_ == Reference::martin_moyce) width_ = a.number("column_width", "m");
    if (reference_ == Reference::huppert) {
      if (dim_ != 2) throw InputError(spec.where, "reference huppert is the 2D (planar) similarity solution: use dimension 2");
      viscosity_ = a.number("viscosity", "Pa.s");
      density_ = a.number("density", "kg/m^3");
      fit_after_ = a.number("fit_after", "s");
    }
    g_ = gravity_magnitude(s);
  }
  std::vector<std::string> columns() const override {
    if (reference_ == Reference::martin_moyce) return {"t", "front", "T", "Z"};
    if (reference_ == Reference::huppert) return {"t", "front", "area"};
    return {"t", "front"};
  }
  void sample(const ParticleStore& store, std::size_t n_fluid, double t) override {
    const double* x = store.f64("position");
    double front = -1e300;
    for (std::size_t i = 0; i < n_fluid; ++i) front = std::max(front, sign_ * x[i * dim_ + axis_]);
    front -= sign_ * origin_;
    if (reference_ == Reference::martin_moyce) {
      rows_.push_back({t, front, t * std::sqrt(2 * g_ / width_), front / width_});
    } else if (reference_ == Reference::huppert) {
      // The current's edge is half a spacing beyond its last particle; its area per unit width is
      // the particles' volume at the reference density.
      const double* m = store.f64("mass");
      double area = 0;
      for (std::size_t i = 0; i < n_fluid; ++i) area += m[i] / density_;
      rows_.push_back({t, front + 0.5 * dx_, area});
    } else {
      rows_.push_back({t, front});
    }
  }
  std::string status() const override {
    return rows_.empty() ? std::string() : fmt::format("{} {:.1f} mm", name_, rows_.back()[1] * 1e3);
  }
  std::string stop_reason() const override {
    if (stop_speed_ <= 0 || !stopped_at(rows_.size())) return {};
    return fmt::format("front speed below {:g} m/s over {:g} s at t = {:.4g} s", stop_speed_, stop_window_, rows_.back()[0]);
  }
  std::string log_line() const override {
    const std::size_t n = rows_.size();
    if (print_interval_ <= 0 || n == 0) return {};
    // Due at the first sample and at the first sample past each multiple of the interval.
    if (n > 1 && std::floor(rows_[n - 1][0] / print_interval_ + 1e-9) == std::floor(rows_[n - 2][0] / print_interval_ + 1e-9)) return {};
    const double v = window_speed(n);
    return fmt::format("t = {:.2f} s  {} = {:.1f} mm  speed = {}", rows_[n - 1][0], name_, rows_[n - 1][1] * 1e3,
                       std::isnan(v) ? std::string("-") : fmt::format("{:.3f} m/s", v));
  }
  std::string final_line() const override {
    if (rows_.empty()) return {};
    const auto& r = rows_.back();
    if (stop_speed_ <= 0) return fmt::format("{}: {:.1f} mm at t = {:.4g} s", name_, r[1] * 1e3, r[0]);
    if (stopped_at(rows_.size()))
      return fmt::format("{} stopped at {:.1f} mm, t = {:.4g} s (speed below {:g} m/s over {:g} s)", name_, r[1] * 1e3, r[0], stop_speed_, stop_window_);
    const double v = window_speed(rows_.size());
    return fmt::format("{} did not stop by t = {:.4g} s: {:.1f} mm, speed {} (criterion: below {:g} m/s over {:g} s, after {:g} s)", name_,
                       r[0], r[1] * 1e3, std::isnan(v) ? std::string("-") : fmt::format("{:.3f} m/s", v), stop_speed_, stop_window_, stop_after_);
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    if (rows_.empty()) return;
    metrics[name_ + "_distance_mm"] = rows_.back()[1] * 1e3;
    if (stop_speed_ > 0) {
      // The run ends at the sample where the criterion fires, so it can only have fired there.
      const bool stopped = stopped_at(rows_.size());
      metrics[name_ + "_stopped"] = stopped;
      if (stopped) metrics[name_ + "_stop_time_s"] = rows_.back()[0];
      metrics[name_ + "_final_speed_m_per_s"] = window_speed(rows_.size());
    }
    if (reference_ == Reference::martin_moyce) finish_martin_moyce(metrics, errors);
    if (reference_ == Reference::huppert) finish_huppert(metrics, errors);
  }

 private:
  void finish_martin_moyce(nlohmann::json& metrics, nlohmann::json& errors) const {
    double worst = 0;
    for (int k = 0; k < 3; ++k) {
      const double T = k + 1.0;
      double Z = std::nan("");
      for (size_t r = 1; r < rows_.size(); ++r)
        if (rows_[r - 1][2] <= T && rows_[r][2] >= T) {
          double w = (T - rows_[r - 1][2]) / (rows_[r][2] - rows_[r - 1][2]);
          Z = rows_[r - 1][3] + w * (rows_[r][3] - rows_[r - 1][3]);
          break;
        }
      metrics[fmt::format("{}_Z_T{}", name_, k + 1)] = Z;
      const double err = (Z - analytic::kMartinMoyceZ[k]) / analytic::kMartinMoyceZ[k];
      metrics[fmt::format("{}_error_T{}", name_, k + 1)] = err;
      worst = std::isnan(err) ? err : std::max(worst, std::abs(err));
    }
    errors.push_back({{"name", name_ + "_vs_martin_moyce"},
                      {"norm", "max over T = 1, 2, 3 of |Z - Z_ref| / Z_ref"},
                      {"value", worst},
                      {"reference", "Martin & Moyce (1952), n^2 = 2, a = 2.25 in: Z = 1.33, 2.30, 3.64"}});
  }

  // Huppert (1982), planar current of area q on a rigid floor: x_N = η_N (ρ g q³ t / 3μ)^{1/5}
  // once the release has been forgotten. Over t ≥ fit_after: the exponent is the least-squares
  // slope of ln x_N against ln t, and η_N follows from the slope of x_N⁵ against t (which a
  // virtual time origin, the memory of the release, does not change).
  void finish_huppert(nlohmann::json& metrics, nlohmann::json& errors) const {
    struct Fit {
      double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
      void add(double x, double y) { n += 1, sx += x, sy += y, sxx += x * x, sxy += x * y; }
      double slope() const { return (n * sxy - sx * sy) / (n * sxx - sx * sx); }
      double intercept() const { return (sy - slope() * sx) / n; }
    } power5, loglog;
    for (const auto& r : rows_)
      if (r[0] >= fit_after_ && r[0] > 0) power5.add(r[0], std::pow(r[1], 5)), loglog.add(std::log(r[0]), std::log(r[1]));
    const std::string ref = "Huppert (1982) planar viscous gravity current, x_N = 1.411 (rho g q^3 t / 3 mu)^(1/5)";
    if (power5.n < 3) {
      errors.push_back({{"name", name_ + "_vs_huppert"}, {"norm", "fewer than 3 samples after fit_after"}, {"value", nullptr}, {"reference", ref}});
      return;
    }
    const double q = rows_.back()[2];
    const double eta = std::pow(power5.slope() * 3 * viscosity_ / (density_ * g_ * q * q * q), 0.2);
    const double exponent = loglog.slope();
    metrics[name_ + "_eta_N"] = eta;
    metrics[name_ + "_exponent"] = exponent;
    metrics[name_ + "_virtual_origin_s"] = -power5.intercept() / power5.slope();
    errors.push_back({{"name", name_ + "_vs_huppert"},
                      {"norm", "|eta_N / 1.411 - 1|, eta_N from the slope of x_N^5 over t >= fit_after"},
                      {"value", std::abs(eta / analytic::kHuppertEtaN - 1)},
                      {"reference", ref}});
    errors.push_back({{"name", name_ + "_exponent_vs_huppert"},
                      {"norm", "|n / 0.2 - 1|, n the slope of ln x_N against ln t over t >= fit_after"},
                      {"value", std::abs(exponent / 0.2 - 1)},
                      {"reference", ref}});
  }

  // Mean front speed over the window ending at sample n-1: (x(t) - x(t - window)) / window, with
  // x(t - window) interpolated between samples; NaN until a whole window has been sampled.
  double window_speed(std::size_t n) const {
    if (n == 0) return std::nan("");
    const double t = rows_[n - 1][0], t0 = t - stop_window_;
    if (t0 < rows_[0][0] - 1e-12) return std::nan("");
    std::size_t k = n - 1;
    while (k > 0 && rows_[k - 1][0] > t0) --k;
    if (k == 0) return (rows_[n - 1][1] - rows_[0][1]) / (t - rows_[0][0]);
    const auto &a = rows_[k - 1], &b = rows_[k];
    const double x0 = a[1] + (t0 - a[0]) / (b[0] - a[0]) * (b[1] - a[1]);
    return (rows_[n - 1][1] - x0) / stop_window_;
  }
  // The stop criterion at sample n-1: a whole window sampled after stop_after, its speed below stop_speed.
  bool stopped_at(std::size_t n) const {
    if (stop_speed_ <= 0 || n == 0 || rows_[n - 1][0] < stop_after_ + stop_window_ - 1e-12) return false;
    const double v = window_speed(n);
    return !std::isnan(v) && std::abs(v) < stop_speed_;
  }

  enum class Reference { none, martin_moyce, huppert };
  int dim_, axis_ = 0, sign_ = 1;
  double dx_, origin_ = 0, width_ = 1, g_ = 9.81;
  double stop_speed_ = 0, stop_window_ = 0.5, stop_after_ = 0, print_interval_ = 0;
  double viscosity_ = 0, density_ = 0, fit_after_ = 0;
  Reference reference_ = Reference::none;
};

// A column at rest: pressure against ρ0 g depth, density error, free-surface drift.
class HydrostaticProbe final : public Probe {
 public:
  HydrostaticProbe(const Scene& s, const ProbeSpec& spec)
      : dim_(s.domain.dim), dx_(s.sph.spacing), eos_(s.sph.sound_speed, s.materials[0].density) {
    ProbeArgs a(s, spec, {"settle"}, {}, {});
    name_ = spec.name;
    settle_ = a.number("settle", "s", 0.5);
    g_ = gravity_magnitude(s);
    rho0_ = s.materials[0].density;
  }
  std::vector<std::string> columns() const override {
    return {"t", "pressure_error", "density_error", "density_deviation", "surface", "surface_drift"};
  }
  void sample(const ParticleStore& store, std::size_t n_fluid, double t) override {
    const double* x = store.f64("position");
    const double* p = store.f64("pressure");
    const double* rho = store.f64("density");
    const int up = dim_ - 1;
    double top = -1e300, bottom = 1e300, deviation = 0;
    for (std::size_t i = 0; i < n_fluid; ++i) {
      top = std::max(top, x[i * dim_ + up]);
      bottom = std::min(bottom, x[i * dim_ + up]);
      deviation = std::max(deviation, std::abs(rho[i] / rho0_ - 1));
    }
    // The free surface lies half a spacing above the top particles; depth is measured from it.
    const double surface = top + 0.5 * dx_, depth = surface - bottom + 0.5 * dx_;
    double sum = 0, rho_err = 0;
    for (std::size_t i = 0; i < n_fluid; ++i) {
      const double p_exact = rho0_ * g_ * (surface - x[i * dim_ + up]);
      sum += (p[i] - p_exact) * (p[i] - p_exact);
      // The density the equation of state needs for the hydrostatic pressure at this depth.
      const double rho_exact = eos_.density(p_exact);
      rho_err = std::max(rho_err, std::abs(rho[i] / rho_exact - 1));
    }
    const double p_err = std::sqrt(sum / n_fluid) / (rho0_ * g_ * depth);
    // Drift from the first sample (kept in the rows, so a resumed run measures from the same start).
    const double top0 = rows_.empty() ? top : rows_.front()[4];
    rows_.push_back({t, p_err, rho_err, deviation, top, (top - top0) / dx_});
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    double p_sum = 0, rho_max = 0, deviation = 0, drift = 0;
    int count = 0;
    for (const auto& r : rows_) {
      rho_max = std::max(rho_max, r[2]);
      deviation = std::max(deviation, r[3]);
      drift = std::max(drift, std::abs(r[5]));
      if (r[0] >= settle_) p_sum += r[1], ++count;
    }
    const double p_err = count ? p_sum / count : std::nan("");
    metrics["pressure_error"] = p_err;
    metrics["max_density_error"] = rho_max;
    metrics["max_density_deviation"] = deviation;
    metrics["max_surface_drift_spacings"] = drift;
    errors.push_back({{"name", "pressure_vs_hydrostatic"},
                      {"norm", fmt::format("RMS over fluid particles of p - rho0 g depth, / (rho0 g H), mean over t >= {:g} s", settle_)},
                      {"value", p_err},
                      {"reference", "p = rho0 g (z_surface - z)"}});
    errors.push_back({{"name", "density_error"},
                      {"norm", "max over particles and time of |rho/rho_hydrostatic - 1|"},
                      {"value", rho_max},
                      {"reference", "Tait density of the hydrostatic pressure at the particle's depth"}});
    errors.push_back({{"name", "surface_drift"}, {"norm", "max over time of |z_top(t) - z_top(0)| / dx"}, {"value", drift},
                      {"reference", "initial free surface"}});
  }

 private:
  int dim_;
  double dx_, settle_ = 0.5, g_ = 9.81, rho0_ = 1000;
  TaitEquationOfState eos_;
};

// Velocity across a channel against plane Poiseuille flow: Newtonian start-up (Morris et al.
// 1997), the steady Bingham plug flow, or steady Newtonian flow over walls with Murata slip.
class ProfileProbe final : public Probe {
 public:
  ProfileProbe(const RunModel& model, const ProbeSpec& spec) : dim_(model.scene().domain.dim) {
    const Scene& s = model.scene();
    ProbeArgs a(s, spec, {"wall", "width", "force", "viscosity", "density", "yield_stress", "steady_after", "slip_yield_stress",
                       "slip_viscosity"},
                {"component", "across", "reference"}, {"times"});
    name_ = spec.name;
    comp_ = a.axis("component", 0, dim_);
    across_ = a.axis("across", 1, dim_);
    const std::string ref = a.word("reference", {"poiseuille", "bingham_poiseuille", "slip_poiseuille"}, "poiseuille");
    bingham_ = ref == "bingham_poiseuille";
    slip_ = ref == "slip_poiseuille";
    wall_ = a.number("wall", "m");
    width_ = a.number("width", "m");
    force_ = a.number("force", "m/s^2");
    if (bingham_) {
      density_ = a.number("density", "kg/m^3");
      eta_ = a.number("viscosity", "Pa.s");
      tau0_ = a.number("yield_stress", "Pa");
      steady_after_ = a.number("steady_after", "s", 0.0);
      const LoadedLaw& law = model.law(s.materials[0].law);
      const auto& info = law.info();
      if (!info.fields.empty() || info.needs_normal_stress)
        throw InputError(spec.where, fmt::format("the bingham_poiseuille reference needs a law without state or normal "
                                                 "stress; '{}' has them", info.name));
      tabulate_law_solution(*law.constitutive);
    } else if (slip_) {
      // Both walls carry the body force: τ_w = ρ F L/2, and the wall slips where τ_w > τ_sy.
      nu_ = a.number("viscosity", "m^2/s");
      density_ = a.number("density", "kg/m^3");
      steady_after_ = a.number("steady_after", "s", 0.0);
      if (steady_after_ > s.time.end)
        throw InputError(spec.key_where.count("steady_after") ? spec.key_where.at("steady_after") : spec.where,
                         fmt::format("steady_after = {:g} s is after the end of the run (time.end = {:g} s)", steady_after_, s.time.end));
      const double tau_sy = a.number("slip_yield_stress", "Pa"), eta_s = a.number("slip_viscosity", "Pa.s/m");
      const double tau_w = density_ * force_ * 0.5 * width_;
      slip_velocity_ = tau_w > tau_sy ? (tau_w - tau_sy) / eta_s : 0.0;
    } else {
      nu_ = a.number("viscosity", "m^2/s");
      times_ = a.list("times", "s");
    }
  }
  double parabola(double y) const { return force_ / (2 * nu_) * (y - wall_) * (width_ - (y - wall_)); }
  double exact(double y, double t) const {
    if (slip_) return slip_velocity_ + parabola(y);
    if (bingham_) return analytic::bingham_poiseuille(y - wall_ - 0.5 * width_, density_ * force_, tau0_, eta_, 0.5 * width_);
    return analytic::poiseuille_transient(y - wall_, t, force_, nu_, width_);
  }
  double scale() const {
    if (slip_) return slip_velocity_ + force_ * width_ * width_ / (8 * nu_);
    return bingham_ ? exact(wall_ + 0.5 * width_, 0) : force_ * width_ * width_ / (8 * nu_);
  }
  // Steady solution for the material's own (regularised) law: the shear stress is G |y| from the
  // centre line whatever the law, so γ̇(y) follows by inverting τ(γ̇) = μ_app(γ̇) γ̇ and u by
  // integrating γ̇ from the wall. Against it the SPH error is discretisation error alone; against
  // the ideal plug flow it also holds the regularisation error.
  void tabulate_law_solution(const ConstitutiveLaw& law) {
    auto stress = [&](double rate) {
      double mu = 0;
      std::uint8_t yielded = 0;
      ConstitutiveBatch b;
      b.n = 1, b.shear_rate = &rate, b.mu_app = &mu, b.yielded = &yielded;
      law.evaluate(b);
      return mu * rate;
    };
    const double G = density_ * force_, h = 0.5 * width_;
    const int n = 4000;
    law_u_.assign(n + 1, 0.0);
    double prev_rate = 0;
    for (int k = n; k >= 0; --k) {  // from the wall (k = n) to the centre line (k = 0)
      const double tau = G * h * k / n;
      double lo = 0, hi = 1;
      while (stress(hi) < tau) hi *= 2;
      for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) (stress(0.5 * (lo + hi)) < tau ? lo : hi) = 0.5 * (lo + hi);
      const double rate = 0.5 * (lo + hi);
      if (k < n) law_u_[k] = law_u_[k + 1] + 0.5 * (rate + prev_rate) * h / n;
      prev_rate = rate;
    }
  }
  double law_exact(double y) const {
    const double s = std::min(1.0, std::abs(y - wall_ - 0.5 * width_) / (0.5 * width_)) * (law_u_.size() - 1);
    const std::size_t k = std::min(static_cast<std::size_t>(s), law_u_.size() - 2);
    return law_u_[k] + (s - k) * (law_u_[k + 1] - law_u_[k]);
  }
  std::vector<std::string> columns() const override {
    if (bingham_) return {"t", "rms_error", "max_velocity", "rms_error_vs_law"};
    if (slip_) return {"t", "rms_error", "max_velocity", "mean_velocity", "slip_velocity"};
    return {"t", "rms_error", "max_velocity"};
  }
  void sample(const ParticleStore& store, std::size_t n_fluid, double t) override {
    const double* x = store.f64("position");
    const double* v = store.f64("velocity");
    double sum = 0, sum_law = 0, vmax = 0, mean = 0, offset = 0;
    for (std::size_t i = 0; i < n_fluid; ++i) {
      const double u = v[i * dim_ + comp_], y = x[i * dim_ + across_];
      sum += (u - exact(y, t)) * (u - exact(y, t));
      if (bingham_) sum_law += (u - law_exact(y)) * (u - law_exact(y));
      if (slip_) mean += u, offset += u - parabola(y);
      vmax = std::max(vmax, u);
    }
    rows_.push_back({t, std::sqrt(sum / n_fluid) / scale(), vmax});
    if (bingham_) rows_.back().push_back(std::sqrt(sum_law / n_fluid) / scale());
    // The slip velocity as the profile's offset from the no-slip parabola, averaged over the fluid.
    if (slip_) rows_.back().push_back(mean / n_fluid), rows_.back().push_back(offset / n_fluid);
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    if (rows_.empty()) return;
    const std::string norm = bingham_ ? "RMS over fluid particles of u - u_exact, / u_plug"
                                      : "RMS over fluid particles of u - u_exact(t), / u_max(steady)";
    if (slip_) {
      // The first fluid layer slides over the wall particles' lattice, which modulates the wall
      // force with the period Δx/u_slip: the slip velocity is averaged over the steady window.
      double worst = 0, slip = 0, lo = INFINITY, hi = -INFINITY;
      int count = 0;
      for (const auto& r : rows_)
        if (r[0] >= steady_after_) worst = std::max(worst, r[1]), slip += r[4], lo = std::min(lo, r[4]), hi = std::max(hi, r[4]), ++count;
      // A run stopped before steady_after has no steady window: the slip is then not measured (null).
      slip = count > 0 ? slip / count : std::numeric_limits<double>::quiet_NaN();
      metrics[name_ + "_error"] = worst;
      metrics[name_ + "_mean_velocity"] = rows_.back()[3];
      metrics[name_ + "_slip_velocity"] = slip;
      metrics[name_ + "_slip_velocity_spread"] = hi - lo;
      metrics[name_ + "_slip_velocity_exact"] = slip_velocity_;
      metrics[name_ + "_scale"] = scale();
      errors.push_back({{"name", name_ + "_vs_slip_poiseuille"},
                        {"norm", fmt::format("RMS over fluid particles of u - u_exact, / (u_slip + u_max parabola), max over t >= {:g} s",
                                             steady_after_)},
                        {"value", worst},
                        {"reference", "steady plane Poiseuille flow on Murata slip walls: u_slip = (rho F L/2 - tau_sy)/eta_s, "
                                      "or 0 below tau_sy, plus the no-slip parabola"}});
      errors.push_back({{"name", name_ + "_slip_velocity_error"},
                        {"norm", fmt::format("(mean of u - parabola over fluid particles, averaged over t >= {:g} s) - u_slip, / "
                                             "(u_slip + u_max parabola)", steady_after_)},
                        {"value", (slip - slip_velocity_) / scale()},
                        {"reference", "u_slip = (rho F L/2 - tau_sy)/eta_s, or 0 below tau_sy"}});
      return;
    }
    if (bingham_) {
      double worst = 0, worst_law = 0;
      for (const auto& r : rows_)
        if (r[0] >= steady_after_) worst = std::max(worst, r[1]), worst_law = std::max(worst_law, r[3]);
      metrics[name_ + "_error"] = worst;
      metrics[name_ + "_error_vs_law"] = worst_law;
      metrics[name_ + "_plug_velocity"] = scale();
      metrics[name_ + "_law_centre_velocity"] = law_u_.front();
      const std::string when = fmt::format(", max over t >= {:g} s", steady_after_);
      errors.push_back({{"name", name_ + "_vs_bingham_plug_flow"},
                        {"norm", norm + when},
                        {"value", worst},
                        {"reference", "steady ideal-Bingham plane Poiseuille flow (analytic solution): discretisation + regularisation"}});
      errors.push_back({{"name", name_ + "_vs_law_steady_flow"},
                        {"norm", norm + when},
                        {"value", worst_law},
                        {"reference", "steady flow of the material's own regularised law (stress G|y| inverted): discretisation alone"}});
      return;
    }
    double worst = 0;
    for (double T : times_) {
      const std::vector<double>* best = nullptr;
      for (const auto& r : rows_)
        if (!best || std::abs(r[0] - T) < std::abs((*best)[0] - T)) best = &r;
      metrics[fmt::format("{}_error_t{:g}", name_, T)] = (*best)[1];
      worst = std::max(worst, (*best)[1]);
    }
    metrics[name_ + "_error"] = worst;
    errors.push_back({{"name", name_ + "_vs_poiseuille_series"},
                      {"norm", norm + ", max over the listed times"},
                      {"value", worst},
                      {"reference", "Morris et al. (1997) series solution of start-up Poiseuille flow"}});
  }

 private:
  int dim_, comp_ = 0, across_ = 1;
  bool bingham_ = false, slip_ = false;
  double slip_velocity_ = 0;
  double wall_ = 0, width_ = 1, force_ = 0, nu_ = 1, eta_ = 1, tau0_ = 0, density_ = 1, steady_after_ = 0;
  std::vector<double> times_;
  std::vector<double> law_u_;  // steady u of the material's law, from the centre line (0) to the wall
};

// Whole-flow motion and compressibility, for the stiff and extreme cases (docs/stability.md): per
// sample the fastest fluid particle, the largest |rho/rho0 - 1| (rho0 of the particle's material),
// the fluid's centroid, mean velocity and largest coordinate along each axis (front, top). From t =
// `after` on, the integral of the largest speed bounds how far any particle moved without tracking
// particles, so a resumed run (which has only the rows) reports the same. Reference free_fall: the
// centroid against c0 + v0 t + g t^2 / 2, for fluid that nothing touches.
class MotionProbe final : public Probe {
 public:
  MotionProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), dx_(s.sph.spacing), gravity_(s.gravity) {
    ProbeArgs a(s, spec, {"after"}, {"reference"}, {});
    name_ = spec.name;
    after_ = a.number("after", "s", 0.0);
    free_fall_ = a.word("reference", {"none", "free_fall"}, "none") == "free_fall";
    for (const auto& m : s.materials) rho0_.push_back(m.density);
  }
  std::vector<std::string> columns() const override {
    std::vector<std::string> c = {"t", "max_speed", "density_deviation"};
    for (const char* what : {"centroid_", "mean_v", "max_"})
      for (int a = 0; a < dim_; ++a) c.push_back(what + std::string(1, static_cast<char>('x' + a)));
    return c;
  }
  void sample(const ParticleStore& store, std::size_t n_fluid, double t) override {
    const double* x = store.f64("position");
    const double* v = store.f64("velocity");
    const double* rho = store.f64("density");
    const std::int32_t* group = store.i32("group");
    double speed2 = 0, deviation = 0, c[3] = {0, 0, 0}, mv[3] = {0, 0, 0}, top[3] = {-1e300, -1e300, -1e300};
    for (std::size_t i = 0; i < n_fluid; ++i) {
      double s2 = 0;
      for (int a = 0; a < dim_; ++a) {
        s2 += v[i * dim_ + a] * v[i * dim_ + a];
        c[a] += x[i * dim_ + a], mv[a] += v[i * dim_ + a];
        top[a] = std::max(top[a], x[i * dim_ + a]);
      }
      speed2 = std::max(speed2, s2);
      deviation = std::max(deviation, std::abs(rho[i] / rho0_[group[i]] - 1));
    }
    std::vector<double> row = {t, std::sqrt(speed2), deviation};
    for (int a = 0; a < dim_; ++a) row.push_back(c[a] / n_fluid);
    for (int a = 0; a < dim_; ++a) row.push_back(mv[a] / n_fluid);
    for (int a = 0; a < dim_; ++a) row.push_back(top[a]);
    rows_.push_back(row);
  }
  std::string status() const override {
    return rows_.empty() ? std::string() : fmt::format("{}: |v| <= {:.3g} m/s, |rho/rho0 - 1| <= {:.3g}", name_, rows_.back()[1], rows_.back()[2]);
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    if (rows_.empty()) return;
    const std::size_t centroid = 3, mean_v = 3 + dim_, extent = 3 + 2 * dim_;
    double deviation = 0, speed = 0, bound = 0;
    const std::vector<double>* ref = nullptr;  // the first sample at or after `after`
    std::vector<double> change(dim_, 0.0);
    for (std::size_t k = 0; k < rows_.size(); ++k) {
      const auto& r = rows_[k];
      deviation = std::max(deviation, r[2]);
      if (r[0] < after_ - 1e-12) continue;
      if (!ref) ref = &r;
      speed = std::max(speed, r[1]);
      if (k > 0 && rows_[k - 1][0] >= after_ - 1e-12) bound += 0.5 * (r[1] + rows_[k - 1][1]) * (r[0] - rows_[k - 1][0]);
      for (int a = 0; a < dim_; ++a) change[a] = std::max(change[a], std::abs(r[extent + a] - (*ref)[extent + a]) / dx_);
    }
    metrics[name_ + "_max_density_deviation"] = deviation;
    if (!ref) return;
    metrics[name_ + "_max_speed"] = speed;
    metrics[name_ + "_displacement_bound_spacings"] = bound / dx_;
    for (int a = 0; a < dim_; ++a) {
      const std::string axis(1, static_cast<char>('x' + a));
      metrics[name_ + "_max_" + axis + "_change_spacings"] = change[a];
      metrics[name_ + "_centroid_" + axis] = rows_.back()[centroid + a];
    }
    if (!free_fall_) return;
    const auto& r0 = rows_.front();
    double worst = 0;
    for (const auto& r : rows_) {
      const double t = r[0] - r0[0];
      double e2 = 0;
      for (int a = 0; a < dim_; ++a) {
        const double exact = r0[centroid + a] + r0[mean_v + a] * t + 0.5 * gravity_[a] * t * t;
        e2 += (r[centroid + a] - exact) * (r[centroid + a] - exact);
      }
      worst = std::max(worst, std::sqrt(e2));
    }
    const double t_end = rows_.back()[0] - r0[0];
    double g = 0;
    for (int a = 0; a < dim_; ++a) g += gravity_[a] * gravity_[a];
    const double fall = 0.5 * std::sqrt(g) * t_end * t_end;
    metrics[name_ + "_free_fall_error"] = fall > 0 ? worst / fall : worst;
    errors.push_back({{"name", name_ + "_vs_free_fall"},
                      {"norm", "max over samples of |c(t) - c_exact(t)|, / (g t_end^2 / 2)"},
                      {"value", fall > 0 ? worst / fall : worst},
                      {"reference", "c_exact = c(0) + v(0) t + g t^2 / 2 (centroid of the fluid)"}});
  }

 private:
  int dim_;
  double dx_, after_ = 0;
  Vec3 gravity_;
  bool free_fall_ = false;
  std::vector<double> rho0_;  // per material
};

// Means of per-particle fields over the moving fluid particles (speed >= min_speed) against time:
// the dissertation's Figs. 5.6-5.8 plot the mean tau_f* and eta_t of VGM against flow time. A law's
// field averages over the particles of the materials that use that law; an engine field over all.
class FieldMeansProbe final : public Probe {
 public:
  FieldMeansProbe(const RunModel& model, const ProbeSpec& spec) : dim_(model.scene().domain.dim) {
    const Scene& s = model.scene();
    ProbeArgs a(s, spec, {"min_speed"}, {}, {"min", "max"}, {"fields"});
    name_ = spec.name;
    // The speed below which the source calls a flow stopped (dissertation §5.4).
    min_speed_ = a.number("min_speed", "m/s", 0.015);
    if (!(min_speed_ >= 0)) throw InputError(a.where("min_speed"), fmt::format("min_speed must be >= 0 m/s, got {:g}", min_speed_));
    // An optional box (min, max; either may be given): only the particles inside it at a sample count,
    // e.g. the lower and the upper half of a column.
    for (int c = 0; c < 3; ++c) lo_[c] = -std::numeric_limits<double>::infinity(), hi_[c] = -lo_[c];
    for (const char* k : {"min", "max"}) {
      const auto v = a.list(k, "m");
      if (v.empty()) continue;
      if (static_cast<int>(v.size()) != dim_) throw InputError(a.where(k), fmt::format("'{}' needs {} coordinates, got {}", k, dim_, v.size()));
      for (int c = 0; c < dim_; ++c) (k[1] == 'i' ? lo_ : hi_)[c] = v[c];
    }
    for (int c = 0; c < dim_; ++c)
      if (!(lo_[c] < hi_[c])) throw InputError(a.where("max"), fmt::format("the box is empty along axis {}: min {:g} >= max {:g}", c, lo_[c], hi_[c]));
    const auto& asked = a.words("fields");
    if (asked.empty()) throw InputError(a.where("fields"), "name at least one field to average");
    // What may be named: each law's one-component fields (bare or as <law>.<field>), and the engine's.
    std::vector<std::string> valid = kEngineFields;
    for (const auto& m : s.materials)
      for (const auto& f : model.law(m.law).info().fields)
        for (const std::string& n : {f.name, model.law(m.law).info().name + "." + f.name})
          if (f.components == 1 && std::find(valid.begin(), valid.end(), n) == valid.end()) valid.push_back(n);
    for (const auto& w : asked) {
      Column col;
      col.label = w;
      col.materials.assign(s.materials.size(), false);
      for (std::size_t m = 0; m < s.materials.size(); ++m) {
        const auto& info = model.law(s.materials[m].law).info();
        for (const auto& f : info.fields) {
          if (f.components != 1 || (w != f.name && w != info.name + "." + f.name)) continue;
          const std::string field = info.name + "." + f.name;
          if (!col.field.empty() && col.field != field)
            throw InputError(a.where("fields"), fmt::format("'{}' is a field of two laws: name {} or {}", w, col.field, field));
          col.field = field, col.materials[m] = true;
        }
      }
      if (col.field.empty() && std::find(kEngineFields.begin(), kEngineFields.end(), w) != kEngineFields.end())
        col.field = w, col.materials.assign(s.materials.size(), true);
      if (col.field.empty()) {
        std::string near = nearest(w, valid);
        throw InputError(a.where("fields"), fmt::format("no per-particle field '{}' to average{}; this scene has: {}", w,
                                                        near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                                                        fmt::join(valid, ", ")));
      }
      columns_.push_back(std::move(col));
    }
    where_ = a.where("fields");
  }
  void check_fields(const ParticleStore& store) const override {
    for (const auto& c : columns_)
      if (!store.has(c.field))
        throw InputError(where_, fmt::format("this scene has no '{}' field to average (shear_rate and mu_app exist with a "
                                             "viscous law, normal_stress with a law that takes a normal stress)",
                                             c.field));
  }
  std::vector<std::string> columns() const override {
    std::vector<std::string> c{"t", "moving"};
    for (const auto& col : columns_) c.push_back(col.label);
    return c;
  }
  void sample(const ParticleStore& store, std::size_t n_fluid, double t) override {
    const double* v = store.f64("velocity");
    const double* x = store.f64("position");
    const std::int32_t* group = store.i32("group");
    std::vector<const double*> f;
    for (const auto& c : columns_) f.push_back(store.f64(c.field));
    std::vector<double> sum(columns_.size(), 0.0), count(columns_.size(), 0.0);
    double moving = 0;
    const double min2 = min_speed_ * min_speed_;
    for (std::size_t i = 0; i < n_fluid; ++i) {
      double v2 = 0;
      for (int a = 0; a < dim_; ++a) v2 += v[i * dim_ + a] * v[i * dim_ + a];
      if (v2 < min2) continue;
      bool inside = true;
      for (int a = 0; a < dim_; ++a) inside = inside && x[i * dim_ + a] >= lo_[a] && x[i * dim_ + a] < hi_[a];
      if (!inside) continue;
      ++moving;
      for (std::size_t k = 0; k < columns_.size(); ++k)
        if (columns_[k].materials[group[i]]) sum[k] += f[k][i], ++count[k];
    }
    std::vector<double> row{t, moving};
    for (std::size_t k = 0; k < columns_.size(); ++k) row.push_back(count[k] > 0 ? sum[k] / count[k] : std::nan(""));
    rows_.push_back(std::move(row));
  }
  // The mean of each field at the first and the last sample with moving particles.
  void finish(nlohmann::json& metrics, nlohmann::json&) const override {
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      const std::vector<double>*first = nullptr, *last = nullptr;
      for (const auto& r : rows_)
        if (!std::isnan(r[2 + k])) last = &r, first = first ? first : &r;
      if (!first) continue;
      metrics[fmt::format("{}_{}_first", name_, columns_[k].label)] = (*first)[2 + k];
      metrics[fmt::format("{}_{}_last", name_, columns_[k].label)] = (*last)[2 + k];
    }
  }

 private:
  inline static const std::vector<std::string> kEngineFields = {"density", "pressure", "shear_rate", "mu_app", "normal_stress"};
  struct Column {
    std::string label, field;     // as the scene names it; the store's name
    std::vector<bool> materials;  // which materials' particles it averages over
  };
  int dim_;
  double min_speed_ = 0.015;
  double lo_[3], hi_[3];  // the box the particles must be in (infinite by default)
  std::vector<Column> columns_;
  SourceLocation where_;
};

// A balance under an outlet: the mass of the particles below a level (along `axis`, the last by
// default) against time, as the balance of the funnel test weighs what has flowed out. The flow
// starts at `start` (the plug pulled); what is above the level then is the initial mass. It ends
// when the container holds at most `empty_fraction` of that (emptied), or when the outflow over
// the last `stall_time` is below `stall_rate` while more is left (no flow); with stop: yes (the
// default) either ends the run. flow_time_s: from the start until the outflow first reaches
// `flow_fraction` of its final value (interpolated between samples), so that a last straggler does
// not set it; mean_outflow_rate_kg_s = outflow_mass_kg / flow_time_s (the source's "total outflow
// mass over the total flowing time").
class BalanceProbe final : public Probe {
 public:
  BalanceProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim) {
    ProbeArgs a(s, spec, {"level", "start", "flow_fraction", "stall_time", "stall_rate", "empty_fraction"}, {"axis", "stop"}, {});
    name_ = spec.name;
    axis_ = a.axis("axis", dim_ - 1, dim_);
    level_ = a.number("level", "m");
    start_ = a.number("start", "s", 0.0);
    flow_fraction_ = a.number("flow_fraction", "", 0.95);
    stall_time_ = a.number("stall_time", "s", 1.0);
    stall_rate_ = a.number("stall_rate", "kg/s", -1.0);
    empty_fraction_ = a.number("empty_fraction", "", 0.01);
    stop_ = a.word("stop", {"yes", "no"}, "yes") == "yes";
    auto check = [&](const char* k, double v, bool ok, const char* range) {
      if (!ok) throw InputError(a.where(k), fmt::format("{} must be {}, got {:g}", k, range, v));
    };
    check("flow_fraction", flow_fraction_, flow_fraction_ > 0 && flow_fraction_ <= 1, "in (0, 1]");
    check("stall_time", stall_time_, stall_time_ > 0, "> 0 s");
    if (a.has("stall_rate")) check("stall_rate", stall_rate_, stall_rate_ > 0, "> 0 kg/s");
    check("empty_fraction", empty_fraction_, empty_fraction_ >= 0 && empty_fraction_ < 1, "in [0, 1)");
    where_ = spec.where;
  }
  void check_fields(const ParticleStore& store) const override {
    if (!store.has("mass")) throw InputError(where_, "a balance probe weighs particles: this method's particles have no 'mass' field");
  }
  std::vector<std::string> columns() const override { return {"t", "outflow_kg", "held_kg"}; }
  void sample(const ParticleStore& store, std::size_t n, double t) override {
    const double* x = store.f64("position");
    const double* m = store.f64("mass");
    double below = 0, above = 0;
    for (std::size_t i = 0; i < n; ++i) (x[i * dim_ + axis_] < level_ ? below : above) += m[i];
    rows_.push_back({t, below, above});
  }
  std::string status() const override {
    return rows_.empty() ? std::string() : fmt::format("{}: out {:.4g} kg, held {:.4g} kg", name_, rows_.back()[1], rows_.back()[2]);
  }
  std::string stop_reason() const override {
    if (!stop_) return {};
    const State st = state();
    if (st.emptied) return fmt::format("emptied (at most {:g} of the initial mass above the level)", empty_fraction_);
    if (st.no_flow) return fmt::format("no flow (outflow below {:.3g} kg/s for {:g} s with {:.3g} kg left)", st.stall_rate, stall_time_, st.held);
    return {};
  }
  void finish(nlohmann::json& metrics, nlohmann::json&) const override {
    const State st = state();
    if (st.first < 0) return;
    const auto& r0 = rows_[st.first];
    const double initial = r0[1] + r0[2], out = rows_.back()[1] - r0[1];
    // The first time the outflow reaches flow_fraction of its final value, between samples.
    double t_flow = rows_.back()[0] - r0[0], t_last = 0;
    bool found = false;
    for (std::size_t k = st.first; k < rows_.size(); ++k) {
      const double o = rows_[k][1] - r0[1];
      if (k > static_cast<std::size_t>(st.first) && o != rows_[k - 1][1] - r0[1]) t_last = rows_[k][0] - r0[0];
      if (found || out <= 0 || o < flow_fraction_ * out) continue;
      found = true;
      const double o0 = rows_[k - (k > static_cast<std::size_t>(st.first))][1] - r0[1];
      const double t0 = rows_[k - (k > static_cast<std::size_t>(st.first))][0], t1 = rows_[k][0];
      const double f = o > o0 ? (flow_fraction_ * out - o0) / (o - o0) : 1.0;
      t_flow = t0 + f * (t1 - t0) - r0[0];
    }
    metrics["initial_mass_kg"] = initial;
    metrics["outflow_mass_kg"] = out;
    metrics["outflow_fraction"] = initial > 0 ? out / initial : 0.0;
    metrics["flow_time_s"] = t_flow;
    metrics["flow_time_fraction"] = flow_fraction_;
    metrics["last_outflow_time_s"] = t_last;
    metrics["mean_outflow_rate_kg_s"] = t_flow > 0 ? out / t_flow : 0.0;
    metrics["no_flow"] = st.no_flow;
    metrics["emptied"] = st.emptied;
    metrics["stall_rate_kg_s"] = st.stall_rate;
    metrics["stall_time_s"] = stall_time_;
  }

 private:
  struct State {
    long first = -1;  // the first row at or after the start
    bool emptied = false, no_flow = false;
    double held = 0, stall_rate = 0;
  };
  State state() const {
    State st;
    for (std::size_t k = 0; k < rows_.size() && st.first < 0; ++k)
      if (rows_[k][0] >= start_ - 1e-12) st.first = static_cast<long>(k);
    if (st.first < 0) return st;
    const auto& r0 = rows_[st.first];
    const auto& last = rows_.back();
    const double initial = r0[1] + r0[2];
    st.held = last[2];
    st.stall_rate = stall_rate_ > 0 ? stall_rate_ : 0.01 * initial;  // default: 1 % of the initial mass per second
    st.emptied = last[2] <= empty_fraction_ * initial;
    if (st.emptied) return st;
    // The latest sample at least stall_time before the last, after the start.
    for (std::size_t k = rows_.size(); k-- > static_cast<std::size_t>(st.first);)
      if (rows_[k][0] <= last[0] - stall_time_ + 1e-12) {
        st.no_flow = (last[1] - rows_[k][1]) / (last[0] - rows_[k][0]) < st.stall_rate;
        break;
      }
    return st;
  }
  int dim_, axis_ = 2;
  double level_ = 0, start_ = 0, flow_fraction_ = 0.95, stall_time_ = 1, stall_rate_ = -1, empty_fraction_ = 0.01;
  bool stop_ = true;
  SourceLocation where_;
};

// The spread of a flow-table test (dissertation §3.3): the mean of `directions` diameters through the
// centre, each the extent of the particles on the table (centre within `layer` of its surface)
// lying within `band` of that diameter's line, from the outer edge on one side to the outer edge
// on the other (a particle's radius, or half a spacing, beyond its centre). Walking out from the
// centre, a side ends at the first gap wider than `gap` between successive centres: grains that
// left the body of the spread (a sphere rolls on without rolling resistance) are not its edge. The run may end when
// the spreading has stopped: the spread radius changed by less than `stop_speed` x `hold` over the
// last `hold` seconds, once the flow has started (the radius grew by that much) and t >= `after`.
// Reads positions (and radii where the method has them) only: the same probe serves SPH and DEM.
class SpreadProbe final : public Probe {
 public:
  SpreadProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), half_spacing_(0.5 * s.sph.spacing) {
    ProbeArgs a(s, spec, {"table", "layer", "band", "gap", "directions", "stop_speed", "hold", "after"}, {"up", "end_run"}, {"centre"});
    name_ = spec.name;
    up_ = a.axis("up", dim_ - 1, dim_);
    table_ = a.number("table", "m", 0.0);
    // 10 mm: the bottom of a spread mortar; a grain thrown up or carried on the lifted cone is not
    // part of the spread.
    layer_ = a.number("layer", "m", 0.01);
    // 5 mm either side of the line: a few grains of 1-2 mm (or SPH spacings) wide.
    band_ = a.number("band", "m", 0.005);
    // 10 mm: 2.5 of the largest grain diameters of the flow-table mortar (Table 4.1, r <= 2 mm).
    gap_ = a.number("gap", "m", 0.01);
    const double dirs = a.number("directions", "", dim_ == 3 ? 4 : 1);
    // A settled spread creeps by a grain now and then: 5 mm/s of the radius held for 0.5 s lets it
    // grow by at most 2.5 mm (5 mm, 2.4 % of the 210 mm spread of series 1) in the last half second.
    stop_speed_ = a.number("stop_speed", "m/s", 0.005);
    hold_ = a.number("hold", "s", 0.5);
    after_ = a.number("after", "s", 0.0);
    end_run_ = a.word("end_run", {"true", "false"}, "true") == "true";
    auto positive = [&](const char* k, double v) {
      if (!(v > 0)) throw InputError(a.where(k), fmt::format("{} must be > 0, got {:g}", k, v));
    };
    positive("layer", layer_), positive("band", band_), positive("gap", gap_), positive("stop_speed", stop_speed_), positive("hold", hold_);
    if (!(after_ >= 0)) throw InputError(a.where("after"), fmt::format("after must be >= 0 s, got {:g}", after_));
    if (dim_ == 2 && dirs != 1) throw InputError(a.where("directions"), "a 2D spread has one diameter (directions: 1)");
    if (dirs != std::floor(dirs) || dirs < 1 || dirs > 36)
      throw InputError(a.where("directions"), fmt::format("directions is a whole number of diameters in 1..36, got {:g}", dirs));
    directions_ = static_cast<int>(dirs);
    const std::vector<double> c = a.list("centre", "m");
    if (!c.empty() && static_cast<int>(c.size()) != dim_ - 1)
      throw InputError(a.where("centre"), fmt::format("centre is the {} in-plane coordinate{} of the spread's centre", dim_ - 1,
                                                      dim_ == 3 ? "s" : ""));
    has_centre_ = !c.empty();
    for (std::size_t k = 0; k < c.size(); ++k) centre_[k] = c[k];
  }
  std::vector<std::string> columns() const override {
    std::vector<std::string> c = {"t", "spread", "speed"};
    for (int k = 0; k < directions_; ++k) c.push_back(fmt::format("d{}", k));
    return c;
  }
  void sample(const ParticleStore& store, std::size_t n_fluid, double t) override {
    const double* x = store.f64("position");
    const double* r = store.has("radius") ? store.f64("radius") : nullptr;
    // The two in-plane axes, and the particles on the table.
    int u = -1, w = -1;
    for (int a = 0; a < dim_; ++a)
      if (a != up_) (u < 0 ? u : w) = a;
    std::vector<std::size_t> on;
    double cu = 0, cw = 0;
    for (std::size_t i = 0; i < n_fluid; ++i)
      if (x[i * dim_ + up_] - table_ <= layer_) {
        on.push_back(i);
        cu += x[i * dim_ + u], cw += w >= 0 ? x[i * dim_ + w] : 0;
      }
    if (has_centre_) cu = centre_[0], cw = centre_[1];
    else if (!on.empty()) cu /= on.size(), cw /= on.size();
    std::vector<double> row = {t, 0, 0};
    double sum = 0;
    for (int k = 0; k < directions_; ++k) {
      const double phi = M_PI * k / directions_, eu = std::cos(phi), ew = std::sin(phi);
      side_[0].clear(), side_[1].clear();
      for (std::size_t i : on) {
        const double du = x[i * dim_ + u] - cu, dw = w >= 0 ? x[i * dim_ + w] - cw : 0;
        if (std::abs(-ew * du + eu * dw) > band_) continue;
        const double along = eu * du + ew * dw, edge = r ? r[i] : half_spacing_;
        side_[along < 0].push_back({std::abs(along), edge});
      }
      double d = 0;
      for (auto& sd : side_) {
        std::sort(sd.begin(), sd.end());
        double last = 0, reach = 0;
        for (const auto& [along, edge] : sd) {
          if (along - last > gap_) break;
          last = along, reach = std::max(reach, along + edge);
        }
        d += reach;
      }
      row.push_back(d);
      sum += d;
    }
    row[1] = sum / directions_;
    if (!rows_.empty() && t > rows_.back()[0]) row[2] = 0.5 * (row[1] - rows_.back()[1]) / (t - rows_.back()[0]);
    rows_.push_back(std::move(row));
  }
  std::string status() const override {
    return rows_.empty() ? std::string() : fmt::format("{} {:.1f} mm", name_, rows_.back()[1] * 1e3);
  }
  std::string stop_reason() const override {
    if (!end_run_ || !scan()) return {};
    return fmt::format("the spread radius changed by less than {:g} m/s x {:g} s over the last {:g} s", stop_speed_, hold_, hold_);
  }
  void finish(nlohmann::json& metrics, nlohmann::json&) const override {
    if (rows_.empty()) return;
    metrics[name_ + "_mm"] = rows_.back()[1] * 1e3;
    metrics[name_ + "_initial_mm"] = rows_.front()[1] * 1e3;
    const auto stop = scan();
    metrics[name_ + "_stopped"] = stop.has_value();
    metrics[name_ + "_stop_time_s"] = stop ? nlohmann::json(*stop) : nlohmann::json(nullptr);
    metrics[name_ + "_stop_speed_m_per_s"] = stop_speed_;
    metrics[name_ + "_hold_s"] = hold_;
  }

 private:
  // When the spreading stopped (the start of the first quiet window), scanning the rows not seen
  // yet. A sample ends a quiet window when the flow has started by then (the radius grew by
  // stop_speed x hold) and over [t - hold, t], which begins at or after `after` and after the first
  // sample, the radius varied by at most stop_speed x hold. Kept from the rows alone: a resumed run
  // rescans its restored rows.
  std::optional<double> scan() const {
    const double limit = stop_speed_ * hold_;
    for (; scanned_ < rows_.size() && !stop_; ++scanned_) {
      const std::size_t k = scanned_;
      started_ = started_ || 0.5 * (rows_[k][1] - rows_.front()[1]) > limit;
      const double t0 = rows_[k][0] - hold_;
      if (!started_ || t0 < after_ - 1e-12 || t0 < rows_.front()[0] - 1e-12) continue;
      double lo = rows_[k][1], hi = lo;
      bool quiet = true;
      for (std::size_t j = k; quiet && j-- > 0 && rows_[j][0] >= t0 - 1e-12;) {
        lo = std::min(lo, rows_[j][1]), hi = std::max(hi, rows_[j][1]);
        quiet = 0.5 * (hi - lo) <= limit;
      }
      if (quiet) stop_ = t0;
    }
    return stop_;
  }
  int dim_, up_ = 2, directions_ = 4;
  double half_spacing_, table_ = 0, layer_ = 0.01, band_ = 0.005, gap_ = 0.01, stop_speed_ = 0.005, hold_ = 0.5, after_ = 0;
  std::vector<std::pair<double, double>> side_[2];  // per sample: (distance from the centre, edge) on each side
  bool end_run_ = true, has_centre_ = false;
  double centre_[2] = {0, 0};
  mutable std::size_t scanned_ = 0;
  mutable bool started_ = false;
  mutable std::optional<double> stop_;
};

// ---- DEM verification probes. They read what every DEM scene has (positions, velocities, spins,
// masses, radii, the walls' shapes) and know no contact law: the analytic value a scene is checked
// against is written in the probe's spec (the scene's comments derive it for its law), or is a
// conservation law or a bound that holds whatever the law.

void require_dem(const Scene& s, const ProbeSpec& spec) {
  if (s.method != "dem") throw InputError(spec.where, fmt::format("a {} probe measures DEM particles: it needs method: dem", spec.type));
}

// A particle id (ids count the particles from 0 in region order, as the regions create them).
std::int64_t particle_id(const ProbeArgs& a, const std::string& k) {
  const double v = a.number(k, "");
  if (!(v >= 0) || v != std::floor(v)) throw InputError(a.where(k), fmt::format("{} is a particle id, a whole number >= 0, got {:g}", k, v));
  return static_cast<std::int64_t>(v);
}
// A list of particle ids; empty when not given.
std::vector<std::int64_t> particle_ids(const ProbeArgs& a, const std::string& k) {
  std::vector<std::int64_t> ids;
  for (double v : a.list(k, "")) {
    if (!(v >= 0) || v != std::floor(v))
      throw InputError(a.where(k), fmt::format("{} lists particle ids, whole numbers >= 0, got {:g}", k, v));
    ids.push_back(static_cast<std::int64_t>(v));
  }
  return ids;
}
// Every id must name a particle of the run (checked once the store is filled).
void check_ids(const ParticleStore& store, const std::vector<std::int64_t>& ids, const SourceLocation& where) {
  std::set<std::int64_t> have(store.ids(), store.ids() + store.size());
  for (auto id : ids)
    if (!have.count(id))
      throw InputError(where, have.empty() ? fmt::format("no particle with id {}: the run has no particles", id)
                                           : fmt::format("no particle with id {} in this run (its ids run from {} to {})", id, *have.begin(),
                                                         *have.rbegin()));
}
std::size_t index_of(const ParticleStore& store, std::int64_t id) {
  const std::int64_t* ids = store.ids();
  return static_cast<std::size_t>(std::find(ids, ids + store.size(), id) - ids);
}
// Store indices of the listed particles, or of all when the list is empty (the store reorders).
std::vector<std::size_t> indices_of(const ParticleStore& store, const std::set<std::int64_t>& ids) {
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i < store.size(); ++i)
    if (ids.empty() || ids.count(store.ids()[i])) at.push_back(i);
  return at;
}
const WallSpec& named_wall(const Scene& s, const ProbeArgs& a, const std::string& name) {
  std::vector<std::string> names;
  for (const auto& w : s.dem.walls) {
    if (w.name == name) return w;
    names.push_back(w.name);
  }
  const std::string near = nearest(name, names);
  throw InputError(a.where("wall"), fmt::format("no wall '{}' under dem.walls{}; walls: {}", name,
                                                near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                                                names.empty() ? std::string("none") : fmt::format("{}", fmt::join(names, ", "))));
}
// A particle's position, velocity and spin as 3-vectors (2D: z = 0, the spin about z).
struct Kinematics {
  Vec3 x{0, 0, 0}, v{0, 0, 0}, w{0, 0, 0};
  double m = 0, r = 0;
};
Kinematics kinematics(const ParticleStore& store, std::size_t i, int dim) {
  Kinematics k;
  const double *x = store.f64("position"), *v = store.f64("velocity"), *w = store.f64("angular_velocity");
  for (int a = 0; a < dim; ++a) k.x[a] = x[i * dim + a], k.v[a] = v[i * dim + a];
  if (dim == 3) k.w = {w[i * 3], w[i * 3 + 1], w[i * 3 + 2]};
  else k.w[2] = w[i];
  k.m = store.f64("mass")[i], k.r = store.f64("radius")[i];
  return k;
}
Vec3 cross(const Vec3& a, const Vec3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
// I = c m r²: a solid sphere (3D), a disc (2D) — geometry, not a contact law.
double inertia_factor(int dim) { return dim == 3 ? 0.4 : 0.5; }

// Where a wall is at time t and how fast it moves: its shape is placed at t = 0, then follows its
// velocity program.
struct WallFrame {
  std::shared_ptr<Shape> shape;
  VelocityProgram motion;
  bool inside = false;  // the particles are inside the solid (a container)
  // Surface gap of a sphere (negative: overlap) and the rate at which it opens.
  std::pair<double, double> gap(const Kinematics& k, double t) const {
    const Vec3 d = motion.empty() ? Vec3{0, 0, 0} : motion.displacement(t);
    const Vec3 vw = motion.empty() ? Vec3{0, 0, 0} : motion.at(t);
    const Vec3 p{k.x[0] - d[0], k.x[1] - d[1], k.x[2] - d[2]};
    Vec3 on, n;
    shape->closest_point(p, on, n);
    const double side = inside ? -1 : 1;  // the particles' side of the surface
    const Vec3 rel{k.v[0] - vw[0], k.v[1] - vw[1], k.v[2] - vw[2]};
    return {side * shape->signed_distance(p) - k.r, side * dot(rel, n)};
  }
  // Unit normal from the surface towards the particles' side.
  Vec3 normal(const Vec3& x, double t) const {
    const Vec3 d = motion.empty() ? Vec3{0, 0, 0} : motion.displacement(t);
    Vec3 on, n;
    shape->closest_point({x[0] - d[0], x[1] - d[1], x[2] - d[2]}, on, n);
    if (inside) n = {-n[0], -n[1], -n[2]};
    return n;
  }
};
WallFrame wall_frame(const WallSpec& w) { return {w.shape, w.motion, w.inside}; }

// Surface gap of two spheres (negative: overlap) and the rate at which it opens.
std::pair<double, double> pair_gap(const Kinematics& p, const Kinematics& q) {
  const Vec3 d{q.x[0] - p.x[0], q.x[1] - p.x[1], q.x[2] - p.x[2]};
  const double dist = std::sqrt(dot(d, d));
  const Vec3 dv{q.v[0] - p.v[0], q.v[1] - p.v[1], q.v[2] - p.v[2]};
  return {dist - p.r - q.r, dot(dv, d) / dist};
}

// The first impact of particle `particle` on particle `other`, or on wall `wall`: per step the
// surface gap (negative: overlap) and the rate at which it opens (along the line of centres, or
// the wall's normal, relative to the wall). The contact lasts while the gap is negative; its
// start and end are interpolated linearly within the step, so the probe samples every step
// (output.probe_interval: 0). The restitution coefficient is the opening rate at the first sample
// after the contact over the closing rate at the last sample before it: the speeds before and
// after the impact when nothing else acts (a field like gravity adds O(g dt)). Errors against
// reference_restitution (absolute) and reference_duration (relative), given by the scene.
class ImpactProbe final : public Probe {
 public:
  ImpactProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), where_(spec.where) {
    ProbeArgs a(s, spec, {"particle", "other", "reference_restitution", "reference_duration"}, {"wall"}, {});
    require_dem(s, spec);
    name_ = spec.name;
    particle_ = particle_id(a, "particle");
    const bool pair = a.has("other"), wall = a.has("wall");
    if (pair == wall)
      throw InputError(spec.where, "an impact probe needs one partner for 'particle': 'other' (a particle id) or 'wall' (a wall's name)");
    if (pair) {
      other_ = particle_id(a, "other");
      if (other_ == particle_) throw InputError(a.where("other"), fmt::format("other is the particle itself ({})", other_));
    } else {
      wall_ = wall_frame(named_wall(s, a, spec.words.at("wall")));
    }
    if (s.output.probe_interval > 0)
      throw InputError(spec.where, fmt::format("an impact probe times the contact within a step: it needs output.probe_interval: 0 "
                                               "(every step), not {:g} s", s.output.probe_interval));
    if (a.has("reference_restitution")) {
      e_ref_ = a.number("reference_restitution", "");
      if (!(*e_ref_ >= 0 && *e_ref_ <= 1))
        throw InputError(a.where("reference_restitution"), fmt::format("reference_restitution must be in [0, 1], got {:g}", *e_ref_));
    }
    if (a.has("reference_duration")) {
      tc_ref_ = a.number("reference_duration", "s");
      if (!(*tc_ref_ > 0)) throw InputError(a.where("reference_duration"), fmt::format("reference_duration must be > 0 s, got {:g}", *tc_ref_));
    }
  }
  void check_fields(const ParticleStore& store) const override {
    std::vector<std::int64_t> ids = {particle_};
    if (!wall_.shape) ids.push_back(other_);
    check_ids(store, ids, where_);
  }
  std::vector<std::string> columns() const override { return {"t", "gap", "opening_rate"}; }
  void sample(const ParticleStore& store, std::size_t, double t) override {
    const Kinematics p = kinematics(store, index_of(store, particle_), dim_);
    if (wall_.shape) {
      const auto [gap, rate] = wall_.gap(p, t);
      rows_.push_back({t, gap, rate});
      return;
    }
    const auto [gap, rate] = pair_gap(p, kinematics(store, index_of(store, other_), dim_));
    rows_.push_back({t, gap, rate});
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    const Hit h = first_contact();
    const bool done = !std::isnan(h.end);
    metrics[name_ + "_contact_start_s"] = h.start;
    metrics[name_ + "_duration_s"] = h.end - h.start;
    metrics[name_ + "_restitution"] = h.e;
    const std::string when = done ? "" : std::isnan(h.start) ? " (no contact in the run: null)" : " (the contact did not end in the run: null)";
    if (e_ref_)
      errors.push_back({{"name", name_ + "_restitution"},
                        {"norm", "|e - e_ref|, e = opening over closing speed, normal, at the samples either side of the first contact" + when},
                        {"value", done ? nlohmann::json(std::abs(h.e - *e_ref_)) : nlohmann::json(nullptr)},
                        {"reference", fmt::format("reference_restitution = {:.6g}, the scene's analytic value", *e_ref_)}});
    if (tc_ref_)
      errors.push_back({{"name", name_ + "_duration"},
                        {"norm", "|t_c / t_c_ref - 1|, t_c between the gap's sign changes, interpolated within the step" + when},
                        {"value", done ? nlohmann::json(std::abs((h.end - h.start) / *tc_ref_ - 1)) : nlohmann::json(nullptr)},
                        {"reference", fmt::format("reference_duration = {:.6g} s, the scene's analytic value", *tc_ref_)}});
  }
  std::string final_line() const override {
    const Hit h = first_contact();
    if (std::isnan(h.end)) return fmt::format("{}: {}", name_, std::isnan(h.start) ? "no contact" : "the contact did not end");
    return fmt::format("{}: restitution {:.6g}, contact duration {:.6g} s", name_, h.e, h.end - h.start);
  }

 private:
  // The first contact: the gap turns negative, then back (NaN where it did not).
  struct Hit {
    double start = NAN, end = NAN, e = NAN;
  };
  Hit first_contact() const {
    Hit h;
    for (std::size_t k = 1; k < rows_.size(); ++k) {
      const double t0 = rows_[k - 1][0], t1 = rows_[k][0], g0 = rows_[k - 1][1], g1 = rows_[k][1];
      if (std::isnan(h.start) && g0 >= 0 && g1 < 0) {
        h.start = t0 + (t1 - t0) * g0 / (g0 - g1);
        h.e = -1 / rows_[k - 1][2];
      } else if (!std::isnan(h.start) && g0 < 0 && g1 >= 0) {
        h.end = t0 + (t1 - t0) * -g0 / (g1 - g0);
        h.e *= rows_[k][2];
        return h;
      }
    }
    h.e = NAN;
    return h;
  }
  int dim_;
  SourceLocation where_;
  std::int64_t particle_ = 0, other_ = -1;
  WallFrame wall_;
  std::optional<double> e_ref_, tc_ref_;
};

// Two particles `particle` and `other` moving apart (a bonded pair pulled open, sheared, twisted or
// bent): per sample the surface gap and the relative rate of the chosen `motion`, with n the unit
// vector from `particle` to `other`, dv and dω their relative velocity and spin:
//   opening (default): dv·n, m/s;   sliding: |dv − (dv·n) n|, m/s;
//   twisting: dω·n, rad/s (3D);     bending: |dω − (dω·n) n|, rad/s (2D: |dω_z|).
// The speed ratio is the rate at the last sample over that at the first: what is left of the
// relative motion once whatever held the pair together (a bond that broke) has taken its energy.
// Error against reference_speed_ratio, absolute.
class SeparationProbe final : public Probe {
 public:
  enum class Motion { opening, sliding, twisting, bending };

  SeparationProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), where_(spec.where) {
    ProbeArgs a(s, spec, {"particle", "other", "reference_speed_ratio"}, {"motion"}, {});
    require_dem(s, spec);
    name_ = spec.name;
    particle_ = particle_id(a, "particle");
    other_ = particle_id(a, "other");
    if (other_ == particle_) throw InputError(a.where("other"), fmt::format("other is the particle itself ({})", other_));
    const std::string motion = a.word("motion", {"opening", "sliding", "twisting", "bending"}, "opening");
    motion_ = motion == "sliding" ? Motion::sliding : motion == "twisting" ? Motion::twisting : motion == "bending" ? Motion::bending : Motion::opening;
    if (motion_ == Motion::twisting && dim_ == 2)
      throw InputError(a.where("motion"), "discs (2D) spin about z alone and cannot twist about their line of centres; use bending");
    if (a.has("reference_speed_ratio")) {
      ref_ = a.number("reference_speed_ratio", "");
      if (!(*ref_ >= 0)) throw InputError(a.where("reference_speed_ratio"), fmt::format("reference_speed_ratio must be >= 0, got {:g}", *ref_));
    }
  }
  void check_fields(const ParticleStore& store) const override { check_ids(store, {particle_, other_}, where_); }
  std::vector<std::string> columns() const override { return {"t", "gap", rate_name()}; }
  void sample(const ParticleStore& store, std::size_t, double t) override {
    const Kinematics p = kinematics(store, index_of(store, particle_), dim_), q = kinematics(store, index_of(store, other_), dim_);
    const auto [gap, opening] = pair_gap(p, q);
    rows_.push_back({t, gap, motion_ == Motion::opening ? opening : rate(p, q)});
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    if (rows_.empty()) return;
    const double u0 = rows_.front()[2], u1 = rows_.back()[2], ratio = u0 != 0 ? u1 / u0 : NAN;
    const std::string unit = motion_ == Motion::opening || motion_ == Motion::sliding ? "m_per_s" : "rad_per_s";
    metrics[name_ + "_initial_" + rate_name() + "_" + unit] = u0;
    metrics[name_ + "_final_" + rate_name() + "_" + unit] = u1;
    metrics[name_ + "_speed_ratio"] = ratio;
    metrics[name_ + "_final_gap_m"] = rows_.back()[1];
    if (ref_)
      errors.push_back({{"name", name_ + "_speed_ratio"},
                        {"norm", fmt::format("|u_end / u_0 - ratio_ref|, u the pair's {} at the last and the first sample{}", rate_name(),
                                             u0 != 0 ? "" : " (the pair was not moving so at the start: null)")},
                        {"value", u0 != 0 ? nlohmann::json(std::abs(ratio - *ref_)) : nlohmann::json(nullptr)},
                        {"reference", fmt::format("reference_speed_ratio = {:.6g}, the scene's analytic value", *ref_)}});
  }

 private:
  std::string rate_name() const {
    switch (motion_) {
      case Motion::sliding: return "sliding_rate";
      case Motion::twisting: return "twisting_rate";
      case Motion::bending: return "bending_rate";
      default: return "opening_rate";
    }
  }
  // The relative sliding velocity or spin of `q` against `p`, split along and across n.
  double rate(const Kinematics& p, const Kinematics& q) const {
    Vec3 n{q.x[0] - p.x[0], q.x[1] - p.x[1], q.x[2] - p.x[2]};
    const double len = std::sqrt(dot(n, n));
    for (double& c : n) c /= len;
    const bool spin = motion_ != Motion::sliding;
    Vec3 d{0, 0, 0};
    for (int a = 0; a < 3; ++a) d[a] = spin ? q.w[a] - p.w[a] : q.v[a] - p.v[a];
    const double along = dot(d, n);
    if (motion_ == Motion::twisting) return along;
    for (int a = 0; a < 3; ++a) d[a] -= along * n[a];
    return std::sqrt(dot(d, d));
  }

  int dim_;
  SourceLocation where_;
  std::int64_t particle_ = 0, other_ = 1;
  Motion motion_ = Motion::opening;
  std::optional<double> ref_;
};

// The mean acceleration of a body along `axis` over the window [from, to]: the change of the
// centre-of-mass velocity of the listed particles (one sphere, or a clump's members, whose
// mass-weighted mean velocity is the clump's) between the first sample at or after `from` and the
// last at or before `to`, over the time between them. With `spin_axis`, the same for the mean
// angular velocity about that axis (a clump's members share one). With `wall` (one particle): the
// slip of its contact point on that wall, the tangential part of v + ω × (−r n), at the window's
// end, as a fraction of the particle's speed (0: rolling without slipping). Errors against
// `reference` (m/s²) and `reference_spin` (rad/s²), relative; against a reference of 0 (a body
// that sticks) the acceleration over |g|, the spin's in rad/s².
class AccelerationProbe final : public Probe {
 public:
  AccelerationProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), where_(spec.where), g_(gravity_magnitude(s)) {
    ProbeArgs a(s, spec, {"from", "to", "reference", "reference_spin"}, {"axis", "spin_axis", "wall"}, {"particles"});
    require_dem(s, spec);
    name_ = spec.name;
    const auto ids = particle_ids(a, "particles");
    ids_.insert(ids.begin(), ids.end());
    axis_ = a.axis("axis", 0, dim_);
    from_ = a.number("from", "s", 0.0);
    to_ = a.number("to", "s", s.time.end);
    if (!(from_ >= 0)) throw InputError(a.where("from"), fmt::format("from must be >= 0 s, got {:g}", from_));
    if (!(to_ > from_)) throw InputError(a.where("to"), fmt::format("to must be after from = {:g} s, got {:g}", from_, to_));
    if (a.has("spin_axis")) {
      // A disc spins about z alone.
      spin_ = dim_ == 3 ? a.axis("spin_axis", 2, 3) : a.word("spin_axis", {"z"}, "z")[0] - 'x';
      has_spin_ = true;
    }
    if (a.has("reference")) ref_ = a.number("reference", "m/s^2");
    if (a.has("reference_spin")) {
      if (!has_spin_) throw InputError(a.where("reference_spin"), "reference_spin needs spin_axis (the axis the spin is about)");
      spin_ref_ = a.number("reference_spin", "1/s^2");
    }
    if (ref_ && *ref_ == 0 && g_ == 0)
      throw InputError(a.where("reference"), "a reference acceleration of 0 is measured against |g|, and this scene has no gravity");
    if (a.has("wall")) {
      if (ids_.size() != 1) throw InputError(a.where("wall"), "the slip on a wall is of one particle: list one id under particles");
      wall_ = wall_frame(named_wall(s, a, spec.words.at("wall")));
    }
  }
  void check_fields(const ParticleStore& store) const override { check_ids(store, {ids_.begin(), ids_.end()}, where_); }
  std::vector<std::string> columns() const override { return {"t", "velocity", "spin", "slip", "speed"}; }
  void sample(const ParticleStore& store, std::size_t, double t) override {
    double m = 0, w = 0;
    Vec3 p{0, 0, 0};
    const auto at = indices_of(store, ids_);
    for (std::size_t i : at) {
      const Kinematics k = kinematics(store, i, dim_);
      for (int c = 0; c < 3; ++c) p[c] += k.m * k.v[c];
      m += k.m, w += k.w[spin_];
    }
    double slip = NAN;
    if (wall_.shape) {
      const Kinematics k = kinematics(store, at[0], dim_);
      const Vec3 n = wall_.normal(k.x, t), arm{-k.r * n[0], -k.r * n[1], -k.r * n[2]}, spin = cross(k.w, arm);
      const Vec3 vw = wall_.motion.empty() ? Vec3{0, 0, 0} : wall_.motion.at(t);
      Vec3 u{k.v[0] + spin[0] - vw[0], k.v[1] + spin[1] - vw[1], k.v[2] + spin[2] - vw[2]};
      const double un = dot(u, n);
      for (int c = 0; c < 3; ++c) u[c] -= un * n[c];
      slip = std::sqrt(dot(u, u));
    }
    rows_.push_back({t, p[axis_] / m, w / at.size(), slip, std::sqrt(dot(p, p)) / m});
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    const std::vector<double>*a = nullptr, *b = nullptr;
    for (const auto& r : rows_) {
      if (!a && r[0] >= from_ - 1e-12) a = &r;
      if (r[0] <= to_ + 1e-12) b = &r;
    }
    const std::string window = fmt::format("mean over [{:g}, {:g}] s", from_, to_);
    const bool ok = a && b && (*b)[0] > (*a)[0];
    const double acc = ok ? ((*b)[1] - (*a)[1]) / ((*b)[0] - (*a)[0]) : NAN;
    const double spin = ok ? ((*b)[2] - (*a)[2]) / ((*b)[0] - (*a)[0]) : NAN;
    metrics[name_ + "_acceleration_m_per_s2"] = acc;
    if (b) metrics[name_ + "_speed_m_per_s"] = (*b)[4];
    if (has_spin_) metrics[name_ + "_spin_acceleration_rad_per_s2"] = spin;
    if (wall_.shape && b) metrics[name_ + "_slip_fraction"] = (*b)[4] > 0 ? (*b)[3] / (*b)[4] : (*b)[3];
    const std::string missing = ok ? "" : " (fewer than two samples in the window: null)";
    auto value = [&](double v) { return ok ? nlohmann::json(v) : nlohmann::json(nullptr); };
    if (ref_)
      errors.push_back({{"name", name_ + "_acceleration"},
                        {"norm", (*ref_ != 0 ? "|a / a_ref - 1|" : "|a| / |g|") + std::string(", a the centre-of-mass acceleration along ") +
                                     static_cast<char>('x' + axis_) + ", " + window + missing},
                        {"value", value(*ref_ != 0 ? std::abs(acc / *ref_ - 1) : std::abs(acc) / g_)},
                        {"reference", fmt::format("reference = {:.6g} m/s^2, the scene's analytic value", *ref_)}});
    if (spin_ref_)
      errors.push_back({{"name", name_ + "_spin_acceleration"},
                        {"norm", (*spin_ref_ != 0 ? "|alpha / alpha_ref - 1|" : "|alpha| in rad/s^2") +
                                     std::string(", alpha the angular acceleration about ") + static_cast<char>('x' + spin_) + ", " + window + missing},
                        {"value", value(*spin_ref_ != 0 ? std::abs(spin / *spin_ref_ - 1) : std::abs(spin))},
                        {"reference", fmt::format("reference_spin = {:.6g} rad/s^2, the scene's analytic value", *spin_ref_)}});
  }

 private:
  int dim_, axis_ = 0, spin_ = 2;
  SourceLocation where_;
  double g_, from_ = 0, to_ = 0;
  bool has_spin_ = false;
  std::set<std::int64_t> ids_;  // empty: every particle
  std::optional<double> ref_, spin_ref_;
  WallFrame wall_;
};

// What a body free of external forces and torques conserves, over the listed particles (default
// all; a clump's members sum to the clump exactly, by the parallel-axis theorem): the angular
// momentum about their centre of mass, Σ m d × v + c m r² ω, the kinetic energy, Σ ½ m v² +
// ½ c m r² ω², and their second moment of mass about the centre, Σ m |d|², which a rigid body
// keeps (c = 2/5 for spheres, 1/2 for discs). Errors: the largest drift from the first sample,
// |L − L0| / |L0|, |E / E0 − 1|, |J / J0 − 1|.
class ConservationProbe final : public Probe {
 public:
  ConservationProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), where_(spec.where) {
    ProbeArgs a(s, spec, {}, {}, {"particles"});
    require_dem(s, spec);
    name_ = spec.name;
    const auto ids = particle_ids(a, "particles");
    ids_.insert(ids.begin(), ids.end());
  }
  void check_fields(const ParticleStore& store) const override { check_ids(store, {ids_.begin(), ids_.end()}, where_); }
  std::vector<std::string> columns() const override { return {"t", "Lx", "Ly", "Lz", "energy", "second_moment"}; }
  void sample(const ParticleStore& store, std::size_t, double t) override {
    std::vector<Kinematics> ks;
    for (std::size_t i : indices_of(store, ids_)) ks.push_back(kinematics(store, i, dim_));
    double M = 0;
    Vec3 X{0, 0, 0};
    for (const auto& k : ks)
      for (int c = 0; c < 3; ++c) X[c] += k.m * k.x[c], M += c == 0 ? k.m : 0;
    for (double& c : X) c /= M;
    const double cf = inertia_factor(dim_);
    Vec3 L{0, 0, 0};
    double E = 0, J = 0;
    for (const auto& k : ks) {
      const Vec3 d{k.x[0] - X[0], k.x[1] - X[1], k.x[2] - X[2]}, l = cross(d, k.v);
      const double I = cf * k.m * k.r * k.r;
      for (int c = 0; c < 3; ++c) L[c] += k.m * l[c] + I * k.w[c];
      E += 0.5 * k.m * dot(k.v, k.v) + 0.5 * I * dot(k.w, k.w);
      J += k.m * dot(d, d);
    }
    rows_.push_back({t, L[0], L[1], L[2], E, J});
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    if (rows_.empty()) return;
    const auto& r0 = rows_.front();
    const double L0 = std::sqrt(r0[1] * r0[1] + r0[2] * r0[2] + r0[3] * r0[3]);
    double dL = 0, dE = 0, dJ = 0;
    for (const auto& r : rows_) {
      double s = 0;
      for (int c = 1; c <= 3; ++c) s += (r[c] - r0[c]) * (r[c] - r0[c]);
      dL = std::max(dL, std::sqrt(s) / L0), dE = std::max(dE, std::abs(r[4] / r0[4] - 1)), dJ = std::max(dJ, std::abs(r[5] / r0[5] - 1));
    }
    metrics[name_ + "_angular_momentum"] = L0;
    metrics[name_ + "_energy_J"] = r0[4];
    const std::string over = fmt::format("max over {} samples", rows_.size());
    const std::string free = "conserved: its value at the first sample (no external force or torque)";
    errors.push_back({{"name", name_ + "_angular_momentum_drift"}, {"norm", "|L - L0| / |L0|, L about the centre of mass, " + over},
                      {"value", dL}, {"reference", free}});
    errors.push_back({{"name", name_ + "_energy_drift"}, {"norm", "|E / E0 - 1|, E the kinetic energy with rotation, " + over},
                      {"value", dE}, {"reference", free}});
    errors.push_back({{"name", name_ + "_rigidity"}, {"norm", "|J / J0 - 1|, J = sum of m |x - X|^2 about the centre of mass, " + over},
                      {"value", dJ}, {"reference", "a rigid body keeps its second moment of mass"}});
  }

 private:
  int dim_;
  SourceLocation where_;
  std::set<std::int64_t> ids_;  // empty: every particle
};

// A settled bed in a box container (`min`, `max`, its inside faces): per sample the kinetic
// energy with rotation, the potential energy in the scene's gravity, the packing fraction (the
// share of `grid`³ points, in the container shrunk by `margin`, up to the bed's top minus
// `margin`, that lie inside a particle; the top is the floor plus twice the mean height of the
// centres above it, the top of a level bed of uniform packing) and the particles that crossed a
// face of the container by more than a tenth of their radius (more than any wall contact
// overlaps). Errors at the last sample: the kinetic energy left over the potential energy the fall
// released since the first sample (at rest: 0), the packing's distance outside [packing_min,
// packing_max] (0 inside), the particles outside (0).
class BedProbe final : public Probe {
 public:
  BedProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), gravity_(s.gravity) {
    ProbeArgs a(s, spec, {"margin", "grid", "packing_min", "packing_max"}, {"up"}, {"min", "max"});
    require_dem(s, spec);
    name_ = spec.name;
    for (const char* k : {"min", "max"}) {
      const auto v = a.list(k, "m");
      if (static_cast<int>(v.size()) != dim_)
        throw InputError(a.where(k), fmt::format("'{}' is a corner of the container: {} coordinates, got {}", k, dim_, v.size()));
      for (int c = 0; c < dim_; ++c) (k[1] == 'i' ? lo_ : hi_)[c] = v[c];
    }
    for (int c = 0; c < dim_; ++c)
      if (!(lo_[c] < hi_[c])) throw InputError(a.where("max"), fmt::format("the container is empty along axis {}: min {:g} >= max {:g}", c, lo_[c], hi_[c]));
    up_ = a.axis("up", dim_ - 1, dim_);
    margin_ = a.number("margin", "m", 0.0);
    if (!(margin_ >= 0)) throw InputError(a.where("margin"), fmt::format("margin must be >= 0 m, got {:g}", margin_));
    const double g = a.number("grid", "", 40);
    if (g != std::floor(g) || g < 2 || g > 200) throw InputError(a.where("grid"), fmt::format("grid is a whole number of points per side in 2..200, got {:g}", g));
    grid_ = static_cast<int>(g);
    pmin_ = a.number("packing_min", "");
    pmax_ = a.number("packing_max", "");
    if (!(pmin_ > 0 && pmin_ < pmax_ && pmax_ <= 1))
      throw InputError(a.where("packing_max"), fmt::format("the packing bounds need 0 < packing_min < packing_max <= 1, got {:g} and {:g}", pmin_, pmax_));
  }
  std::vector<std::string> columns() const override { return {"t", "kinetic_energy", "potential_energy", "packing", "outside", "top"}; }
  void sample(const ParticleStore& store, std::size_t, double t) override {
    const std::size_t n = store.size();
    std::vector<Kinematics> ks;
    double ke = 0, pe = 0, mean_up = 0, outside = 0;
    const double cf = inertia_factor(dim_);
    for (std::size_t i = 0; i < n; ++i) {
      const Kinematics k = kinematics(store, i, dim_);
      ke += 0.5 * k.m * dot(k.v, k.v) + 0.5 * cf * k.m * k.r * k.r * dot(k.w, k.w);
      pe -= k.m * (gravity_[0] * k.x[0] + gravity_[1] * k.x[1] + gravity_[2] * k.x[2]);
      mean_up += k.x[up_] / n;
      bool out = false;
      for (int c = 0; c < dim_; ++c) out = out || k.x[c] < lo_[c] + 0.9 * k.r || k.x[c] > hi_[c] - 0.9 * k.r;
      outside += out;
      ks.push_back(k);
    }
    const double top = lo_[up_] + 2 * (mean_up - lo_[up_]);
    // Grid points inside a particle, marked particle by particle over its bounding box.
    Vec3 a{0, 0, 0}, b{0, 0, 0}, h{1, 1, 1};
    for (int c = 0; c < dim_; ++c) a[c] = lo_[c] + margin_, b[c] = (c == up_ ? std::min(hi_[c], top) : hi_[c]) - margin_, h[c] = (b[c] - a[c]) / grid_;
    double packing = NAN;
    bool room = true;
    for (int c = 0; c < dim_; ++c) room = room && b[c] > a[c];
    if (room) {
      const int g = grid_, gz = dim_ == 3 ? g : 1;
      std::vector<char> in(static_cast<std::size_t>(g) * g * gz, 0);
      for (const auto& k : ks) {
        int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
        for (int c = 0; c < dim_; ++c) {
          lo[c] = std::max(0, static_cast<int>(std::floor((k.x[c] - k.r - a[c]) / h[c] - 0.5)));
          hi[c] = std::min(g - 1, static_cast<int>(std::ceil((k.x[c] + k.r - a[c]) / h[c] - 0.5)));
        }
        for (int i = lo[0]; i <= hi[0]; ++i)
          for (int j = lo[1]; j <= hi[1]; ++j)
            for (int l = lo[2]; l <= hi[2]; ++l) {
              const int idx[3] = {i, j, l};
              double d2 = 0;
              for (int c = 0; c < dim_; ++c) {
                const double d = a[c] + (idx[c] + 0.5) * h[c] - k.x[c];
                d2 += d * d;
              }
              if (d2 < k.r * k.r) in[(static_cast<std::size_t>(i) * g + j) * gz + l] = 1;
            }
      }
      packing = static_cast<double>(std::count(in.begin(), in.end(), 1)) / static_cast<double>(in.size());
    }
    rows_.push_back({t, ke, pe, packing, outside, top});
  }
  void finish(nlohmann::json& metrics, nlohmann::json& errors) const override {
    if (rows_.empty()) return;
    const auto &r0 = rows_.front(), &r = rows_.back();
    const double released = r0[2] - r[2], phi = r[3];
    metrics[name_ + "_kinetic_energy_J"] = r[1];
    metrics[name_ + "_released_energy_J"] = released;
    metrics[name_ + "_packing_fraction"] = phi;
    metrics[name_ + "_sampled_height_m"] = r[5] - lo_[up_] - 2 * margin_;
    metrics[name_ + "_outside"] = r[4];
    errors.push_back({{"name", name_ + "_kinetic_energy"},
                      {"norm", "kinetic energy (with rotation) at the end / potential energy released since the start"},
                      {"value", released > 0 ? nlohmann::json(r[1] / released) : nlohmann::json(nullptr)},
                      {"reference", "a bed at rest: 0"}});
    errors.push_back({{"name", name_ + "_packing"},
                      {"norm", fmt::format("distance of the packing fraction at the end ({} grid points per side in the bed's interior) "
                                           "outside [packing_min, packing_max]", grid_)},
                      {"value", std::isnan(phi) ? nlohmann::json(nullptr) : nlohmann::json(std::max({0.0, pmin_ - phi, phi - pmax_}))},
                      {"reference", fmt::format("a random packing: {:g} <= phi <= {:g}", pmin_, pmax_)}});
    errors.push_back({{"name", name_ + "_outside"}, {"norm", "particles across a face of the container by more than 0.1 r, at the end"},
                      {"value", r[4]}, {"reference", "none: 0"}});
  }
  std::string final_line() const override {
    if (rows_.empty()) return {};
    const auto& r = rows_.back();
    return fmt::format("{}: kinetic energy {:.3g} J of {:.3g} J released, packing {:.4f}, {:g} outside", name_, r[1], rows_.front()[2] - r[2], r[3], r[4]);
  }

 private:
  int dim_, up_ = 2, grid_ = 40;
  Vec3 gravity_;
  double lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0}, margin_ = 0, pmin_ = 0, pmax_ = 1;
};

}  // namespace

std::string Probe::csv() const {
  std::string s = fmt::format("{}\n", fmt::join(columns(), ","));
  for (const auto& r : rows_) s += fmt::format("{:.10g}\n", fmt::join(r, ","));
  return s;
}

std::vector<std::unique_ptr<Probe>> make_probes(const RunModel& model) {
  const Scene& scene = model.scene();
  std::vector<std::unique_ptr<Probe>> probes;
  std::set<std::string> names;
  for (const auto& spec : scene.probes) {
    if (!names.insert(spec.name).second) throw InputError(spec.where, fmt::format("two probes are named '{}'", spec.name));
    if (spec.type == "front") probes.push_back(std::make_unique<FrontProbe>(scene, spec));
    else if (spec.type == "hydrostatic") probes.push_back(std::make_unique<HydrostaticProbe>(scene, spec));
    else if (spec.type == "motion") probes.push_back(std::make_unique<MotionProbe>(scene, spec));
    else if (spec.type == "field_means") probes.push_back(std::make_unique<FieldMeansProbe>(model, spec));
    else if (spec.type == "balance") {
      // Its metrics have fixed names (outflow_mass_kg, ...): one balance per scene.
      for (const auto& p : probes)
        if (dynamic_cast<const BalanceProbe*>(p.get())) throw InputError(spec.where, "a scene has at most one balance probe");
      probes.push_back(std::make_unique<BalanceProbe>(scene, spec));
    }
    else if (spec.type == "spread") probes.push_back(std::make_unique<SpreadProbe>(scene, spec));
    else if (spec.type == "impact") probes.push_back(std::make_unique<ImpactProbe>(scene, spec));
    else if (spec.type == "separation") probes.push_back(std::make_unique<SeparationProbe>(scene, spec));
    else if (spec.type == "acceleration") probes.push_back(std::make_unique<AccelerationProbe>(scene, spec));
    else if (spec.type == "conservation") probes.push_back(std::make_unique<ConservationProbe>(scene, spec));
    else if (spec.type == "bed") probes.push_back(std::make_unique<BedProbe>(scene, spec));
    else probes.push_back(std::make_unique<ProfileProbe>(model, spec));
  }
  return probes;
}

}  // namespace cf
