#include "probes/probe_args.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <set>

#include <fmt/format.h>


namespace cf {
namespace {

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
    using P = ParamSpec;
    ProbeArgs a(s, spec,
                {P::number("level", "m", "the balance's level along the axis: what is below has flowed out"),
                 P::number("start", "s", "the flow starts (the plug is pulled)").defaults_to(0),
                 P::number("flow_fraction", "", "the flow time ends when the outflow reaches this fraction of its final value")
                     .defaults_to(0.95)
                     .above(0)
                     .at_most(1),
                 P::number("stall_time", "s", "no flow: the outflow over this long is below stall_rate").defaults_to(1).above(0),
                 // Not given: 1 % of the initial mass per second (the default is a marker, never read as a rate).
                 P::number("stall_rate", "kg/s", "the outflow rate below which the flow has stalled").defaults_to(-1).above(0),
                 P::number("empty_fraction", "", "the container is empty when it holds at most this fraction")
                     .defaults_to(0.01)
                     .at_least(0)
                     .below(1)},
                {"axis", "stop"}, {});
    name_ = spec.name;
    axis_ = a.axis("axis", dim_ - 1, dim_);
    level_ = a.number("level");
    start_ = a.number("start");
    flow_fraction_ = a.number("flow_fraction");
    stall_time_ = a.number("stall_time");
    stall_rate_ = a.number("stall_rate");
    empty_fraction_ = a.number("empty_fraction");
    stop_ = a.word("stop", {"yes", "no"}, "yes") == "yes";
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
    using P = ParamSpec;
    ProbeArgs a(s, spec,
                {P::number("table", "m", "the table's surface along up").defaults_to(0),
                 // 10 mm: the bottom of a spread mortar; a grain thrown up or carried on the lifted
                 // cone is not part of the spread.
                 P::number("layer", "m", "particles with their centre within this of the table count").defaults_to(0.01).above(0),
                 // 5 mm either side of the line: a few grains of 1-2 mm (or SPH spacings) wide.
                 P::number("band", "m", "the half-width of a diameter's band").defaults_to(0.005).above(0),
                 // 10 mm: 2.5 of the largest grain diameters of the flow-table mortar (Table 4.1, r <= 2 mm).
                 P::number("gap", "m", "a side ends at the first gap this wide between successive centres")
                     .defaults_to(0.01)
                     .above(0),
                 P::number("directions", "", "how many diameters (default 4 in 3D, 1 in 2D)"),
                 // A settled spread creeps by a grain now and then: 5 mm/s of the radius held for 0.5 s
                 // lets it grow by at most 2.5 mm (5 mm, 2.4 % of the 210 mm spread of series 1) in the
                 // last half second.
                 P::number("stop_speed", "m/s", "the spreading has stopped below this radius speed").defaults_to(0.005).above(0),
                 P::number("hold", "s", "... held this long").defaults_to(0.5).above(0),
                 P::number("after", "s", "and not before").defaults_to(0).at_least(0)},
                {"up", "end_run"}, {"centre"});
    name_ = spec.name;
    up_ = a.axis("up", dim_ - 1, dim_);
    table_ = a.number("table");
    layer_ = a.number("layer");
    band_ = a.number("band");
    gap_ = a.number("gap");
    const double dirs = a.number("directions", dim_ == 3 ? 4 : 1);
    stop_speed_ = a.number("stop_speed");
    hold_ = a.number("hold");
    after_ = a.number("after");
    end_run_ = a.word("end_run", {"true", "false"}, "true") == "true";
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

}  // namespace

std::unique_ptr<Probe> make_balance_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<BalanceProbe>(model.scene(), spec);
}

std::unique_ptr<Probe> make_spread_probe(const RunModel& model, const ProbeSpec& spec) {
  return std::make_unique<SpreadProbe>(model.scene(), spec);
}

}  // namespace cf
