#include "probes/probe_args.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>

#include <fmt/format.h>

#include "methods/sph/equation_of_state.hpp"
#include "plugin/registry.hpp"
#include "probes/analytic.hpp"

namespace cf {
namespace {

// Farthest fluid particle along an axis: the surge front of a dam break, the L-flow front.
class FrontProbe final : public Probe {
 public:
  FrontProbe(const Scene& s, const ProbeSpec& spec) : dim_(s.domain.dim), dx_(s.sph.spacing) {
    using P = ParamSpec;
    ProbeArgs a(s, spec,
                {P::number("origin", "m", "the front is measured from here along the axis").defaults_to(0),
                 P::number("column_width", "m", "the initial column's width (reference martin_moyce)"),
                 P::number("viscosity", "Pa.s", "the current's dynamic viscosity (reference huppert)"),
                 P::number("density", "kg/m^3", "the current's density (reference huppert)"),
                 P::number("fit_after", "s", "the similarity fit starts here (reference huppert)"),
                 P::number("stop_speed", "m/s", "the run ends when the front is slower (0: never stop)").defaults_to(0).at_least(0),
                 P::number("stop_window", "s", "the front speed is taken over this window").defaults_to(0.5).above(0),
                 P::number("stop_after", "s", "the stop criterion is looked at from here on").defaults_to(0).at_least(0),
                 P::number("print_interval", "s", "a line on stdout this often (0: no lines)").defaults_to(0).at_least(0)},
                {"axis", "reference"}, {});
    name_ = spec.name;
    // "-x" measures against the axis: the front of a spread on the far side of its centre.
    std::vector<std::string> axes = {"x", "y", "-x", "-y"};
    if (dim_ == 3) axes.insert(axes.end(), {"z", "-z"});
    const std::string axis = a.word("axis", axes, "x");
    sign_ = axis[0] == '-' ? -1 : 1;
    axis_ = axis.back() - 'x';
    origin_ = a.number("origin");
    stop_speed_ = a.number("stop_speed");
    stop_window_ = a.number("stop_window");
    stop_after_ = a.number("stop_after");
    print_interval_ = a.number("print_interval");
    const std::string ref = a.word("reference", {"none", "martin_moyce", "huppert"}, "none");
    reference_ = ref == "martin_moyce" ? Reference::martin_moyce : ref == "huppert" ? Reference::huppert : Reference::none;
    if (reference_ == Reference::martin_moyce) width_ = a.number("column_width");
    if (reference_ == Reference::huppert) {
      if (dim_ != 2) throw InputError(spec.where, "reference huppert is the 2D (planar) similarity solution: use dimension 2");
      viscosity_ = a.number("viscosity");
      density_ = a.number("density");
      fit_after_ = a.number("fit_after");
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
      return fmt::format("{} stopped at {:.1f} mm, t = {:.4g} s (speed below {:g} m/s over {:g} s; seen at {:.4g} s)", name_,
                         r[1] * 1e3, stop_time(), stop_speed_, stop_window_, r[0]);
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
      if (stopped) metrics[name_ + "_stop_time_s"] = stop_time();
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
  // When the front stopped, not when the criterion could first fire (stop_after + stop_window): the
  // time its speed fell below stop_speed for good (the source's "flow regarded as stopped when the
  // speed < 0.015 m/s", dissertation 5.4). A window's speed is the mean over it, so it is dated at
  // the window's centre: the centre of the earliest window from which on every window is slower.
  // The front may have stopped before stop_after (the gate still lifting).
  double stop_time() const {
    std::size_t k = rows_.size() - 1;  // window_speed(k + 1) is the window ending at sample k
    while (k > 0) {
      const double v = window_speed(k);
      if (std::isnan(v) || std::abs(v) >= stop_speed_) break;
      --k;
    }
    return rows_[k][0] - 0.5 * stop_window_;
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
    ProbeArgs a(s, spec, {ParamSpec::number("settle", "s", "the errors are averaged over t >= settle").defaults_to(0.5)}, {}, {});
    name_ = spec.name;
    settle_ = a.number("settle");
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
    using P = ParamSpec;
    // The Bingham reference takes the plastic viscosity; the Newtonian ones the kinematic viscosity.
    const bool plastic = spec.words.count("reference") && spec.words.at("reference") == "bingham_poiseuille";
    ProbeArgs a(s, spec,
                {P::number("wall", "m", "the lower wall's coordinate across the channel"),
                 P::number("width", "m", "the channel's width"),
                 P::number("force", "m/s^2", "the body force per unit mass driving the flow"),
                 plastic ? P::number("viscosity", "Pa.s", "the plastic viscosity eta_b")
                         : P::number("viscosity", "m^2/s", "the kinematic viscosity nu"),
                 P::number("density", "kg/m^3", "the fluid's density (references bingham_poiseuille, slip_poiseuille)"),
                 P::number("yield_stress", "Pa", "the yield stress tau0 (reference bingham_poiseuille)"),
                 P::number("steady_after", "s", "the flow is steady from here on").defaults_to(0),
                 P::number("slip_yield_stress", "Pa", "the walls' slip yield stress (reference slip_poiseuille)"),
                 P::number("slip_viscosity", "Pa.s/m", "the walls' slip viscosity (reference slip_poiseuille)")},
                {"component", "across", "reference"}, {"times"});
    name_ = spec.name;
    comp_ = a.axis("component", 0, dim_);
    across_ = a.axis("across", 1, dim_);
    const std::string ref = a.word("reference", {"poiseuille", "bingham_poiseuille", "slip_poiseuille"}, "poiseuille");
    bingham_ = ref == "bingham_poiseuille";
    slip_ = ref == "slip_poiseuille";
    wall_ = a.number("wall");
    width_ = a.number("width");
    force_ = a.number("force");
    if (bingham_) {
      density_ = a.number("density");
      eta_ = a.number("viscosity");
      tau0_ = a.number("yield_stress");
      steady_after_ = a.number("steady_after");
      const ResolvedPlugin& law = model.law(s.materials[0].law);
      const auto& info = law.info();
      if (!info.fields.empty() || info.needs_normal_stress)
        throw InputError(spec.where, fmt::format("the bingham_poiseuille reference needs a law without state or normal "
                                                 "stress; '{}' has them", info.name));
      tabulate_law_solution(*law.constitutive);
    } else if (slip_) {
      // Both walls carry the body force: τ_w = ρ F L/2, and the wall slips where τ_w > τ_sy.
      nu_ = a.number("viscosity");
      density_ = a.number("density");
      steady_after_ = a.number("steady_after");
      if (steady_after_ > s.time.end)
        throw InputError(spec.key_where.count("steady_after") ? spec.key_where.at("steady_after") : spec.where,
                         fmt::format("steady_after = {:g} s is after the end of the run (time.end = {:g} s)", steady_after_, s.time.end));
      const double tau_sy = a.number("slip_yield_stress"), eta_s = a.number("slip_viscosity");
      const double tau_w = density_ * force_ * 0.5 * width_;
      slip_velocity_ = tau_w > tau_sy ? (tau_w - tau_sy) / eta_s : 0.0;
    } else {
      nu_ = a.number("viscosity");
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
    ProbeArgs a(s, spec, {ParamSpec::number("after", "s", "the travel bound integrates from here on").defaults_to(0)}, {"reference"}, {});
    name_ = spec.name;
    after_ = a.number("after");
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
    // 0.015 m/s: the speed below which the source calls a flow stopped (dissertation §5.4).
    ProbeArgs a(s, spec, {ParamSpec::number("min_speed", "m/s", "only particles this fast count").defaults_to(0.015).at_least(0)}, {},
                {"min", "max"}, {"fields"});
    name_ = spec.name;
    min_speed_ = a.number("min_speed");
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

}  // namespace

std::unique_ptr<Probe> make_front_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<FrontProbe>(model.scene(), spec);
}

std::unique_ptr<Probe> make_hydrostatic_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<HydrostaticProbe>(model.scene(), spec);
}

std::unique_ptr<Probe> make_velocity_profile_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<ProfileProbe>(model, spec);
}

std::unique_ptr<Probe> make_motion_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<MotionProbe>(model.scene(), spec);
}

std::unique_ptr<Probe> make_field_means_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<FieldMeansProbe>(model, spec);
}

}  // namespace cf
