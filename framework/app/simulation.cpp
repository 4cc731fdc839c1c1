#include "app/simulation.hpp"

#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/wait_policy.hpp"
#include "core/errors.hpp"
#include "core/particle_store.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/vtk_writer.hpp"
#include "methods/dem/dem.hpp"
#include "methods/sph/sph.hpp"
#include "plugin/registry.hpp"
#include "probes/probes.hpp"
#include "version.hpp"

namespace cf {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

struct Prepared {
  Scene scene;
  std::unique_ptr<PluginLoader> loader;
  std::unique_ptr<Method> method;
  ParticleStore store;
  std::vector<std::unique_ptr<Probe>> probes;
  std::vector<std::string> warnings;  // printed at the start, recorded in summary.json
};

// SPEC §1 (Morris et al. 1997): the density of a weakly compressible fluid stays within delta of
// rho0 if c0^2 >= max(g L, V^2) / delta; delta = 1 %. L is the depth of the deepest fluid particle
// below the top of the fluid, along gravity (its hydrostatic density error is g L / c0^2), V the
// fastest speed the scene prescribes (initial velocities, wall motions). A softer c0 is warned
// about, not refused: it is a legitimate trade of accuracy for a larger step in a quick run, and a
// density error that actually grows too large still stops the run (sph.max_density_error).
std::optional<std::string> compressibility_warning(const Scene& s, const ParticleStore& store, std::size_t n_fluid) {
  constexpr double kDelta = 0.01;
  const int dim = s.domain.dim;
  double g = 0;
  for (int a = 0; a < dim; ++a) g += s.gravity[a] * s.gravity[a];
  g = std::sqrt(g);
  const double* x = store.f64("position");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < n_fluid && g > 0; ++i) {
    double up = 0;
    for (int a = 0; a < dim; ++a) up -= x[i * dim + a] * s.gravity[a] / g;
    lo = std::min(lo, up), hi = std::max(hi, up);
  }
  const double depth = g > 0 && n_fluid > 0 ? hi - lo + 0.5 * s.sph.spacing : 0;
  double v2 = 0;
  auto speed2 = [&](const Vec3& v) { return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]; };
  for (const auto& r : s.regions) v2 = std::max(v2, speed2(r.velocity));
  for (const auto& b : s.boundaries)
    for (const auto& v : b.motion.velocity) v2 = std::max(v2, speed2(v));
  const double c0 = s.sph.sound_speed, expected = std::max(g * depth, v2) / (c0 * c0);
  if (expected <= kDelta) return std::nullopt;
  std::string where = "sph.sound_speed";
  for (const auto& v : s.values)
    if (v.path == "sph.sound_speed") where = fmt::format("{} ({})", v.path, v.source);
  return fmt::format("{}: c0 = {:g} m/s is below the Morris et al. criterion c0^2 >= max(g L, V^2) / delta for delta = 1 % "
                     "(g L = {:.3g} m^2/s^2 with L = {:.3g} m, V = {:.3g} m/s: needs c0 >= {:.3g} m/s); expect a density "
                     "error |rho/rho0 - 1| of about {:.2g} % (max(g L, V^2) / c0^2)",
                     where, c0, g * depth, depth, std::sqrt(v2), std::sqrt(std::max(g * depth, v2) / kDelta), 100 * expected);
}

void set_threads(const Scene& scene, int requested);

// threads: as RunOptions::threads; set before the method's set-up, which may run a settle stage.
std::unique_ptr<Prepared> prepare(const std::string& file, const std::string& text, const Overrides& overrides, int threads,
                                  const std::string& variant = "", bool skip_stages = false) {
  auto p = std::make_unique<Prepared>();
  p->scene = text.empty() ? parse_scene_file(file, overrides, variant) : parse_scene_text(text, file, overrides);
  set_threads(p->scene, threads);
  p->loader = std::make_unique<PluginLoader>(PluginLoader::search_path(p->scene.plugin_paths));
  resolve_plugins(p->scene, *p->loader);
  p->probes = make_probes(p->scene);
  p->method = p->scene.method == "dem" ? make_dem(p->scene) : make_sph(p->scene);
  if (skip_stages) p->method->skip_set_up_stages();
  p->method->setup(p->store);
  for (const auto& pr : p->probes) pr->check_fields(p->store);
  p->warnings = p->method->warnings();
  // The weak-compressibility criterion is SPH's: a DEM scene has no sound speed.
  if (p->scene.method == "sph")
    if (auto w = compressibility_warning(p->scene, p->store, p->method->fluid_count())) p->warnings.push_back(*w);
  return p;
}

std::string human_bytes(double b) {
  if (b >= 1 << 20) return fmt::format("{:.1f} MiB", b / (1 << 20));
  if (b >= 1 << 10) return fmt::format("{:.1f} KiB", b / (1 << 10));
  return fmt::format("{:.0f} B", b);
}

void explain(const Prepared& p, std::ostream& out) {
  const Scene& s = p.scene;
  out << fmt::format("scene: {} ({}){}\n", s.name, s.file, s.variant.empty() ? "" : ", variant " + s.variant);
  out << "plugins loaded:\n";
  for (const auto& rp : p.loader->loaded())
    out << fmt::format("  {} {} {} from {}\n", to_string(rp.info.kind), rp.info.name, rp.info.version, rp.library);
  p.method->explain(out);
  for (const auto& w : p.warnings) out << "warning: " << w << "\n";
  out << fmt::format("fields ({} particles):\n", p.store.size());
  for (const auto& d : p.store.fields())
    out << fmt::format("  {:<24} {:>3} x {:<3} {:>3} B  {}{}  [{}]\n", d.name, d.components, to_string(d.type),
                       d.components * element_size(d.type), d.output ? "vtk " : "", d.restart ? "restart" : "", d.owner);
  out << fmt::format("bytes per particle: {}\n", p.store.bytes_per_particle());
  out << fmt::format("particle store: {} allocated; neighbour lists: {}\n", human_bytes(double(p.store.allocated_bytes())),
                     human_bytes(double(p.method->auxiliary_bytes())));
  out << "resolved values (SI):\n";
  for (const auto& v : s.values) out << fmt::format("  {:<40} = {:<12g} {:<8} [{}]\n", v.path, v.value, v.unit, v.source);
}

class Runner {
 public:
  Runner(Prepared& p, const RunOptions& opts) : p_(p), opts_(opts), vtk_(opts.out_dir, "particles", p.scene.domain.dim) {}

  int run(bool resumed) {
    const Scene& s = p_.scene;
    auto start = Clock::now();
    auto last_ckpt = start, last_progress = start;
    const bool progress = !opts_.quiet && isatty(STDERR_FILENO);
    MethodClock& clock = p_.method->clock();
    if (!resumed) {
      sample_probes();
      write_vtk();
    }
    for (const auto& w : p_.warnings) std::cerr << "cfsim: warning: " << w << "\n";
    std::string status = "completed", diagnostic;
    int code = 0;
    try {
      while (clock.time < s.time.end && (s.time.max_steps == 0 || clock.step < s.time.max_steps)) {
        p_.method->prepare(p_.store);
        if (s.output.checkpoint_interval > 0 &&
            std::chrono::duration<double>(Clock::now() - last_ckpt).count() >= s.output.checkpoint_interval) {
          checkpoint(wall(start));
          last_ckpt = Clock::now();
        }
        StepStats st = p_.method->advance(p_.store);
        if (st.limiter != "end") stats_.dt_min = std::min(stats_.dt_min, st.dt), stats_.dt_max = std::max(stats_.dt_max, st.dt);
        ++stats_.limiter_steps[st.limiter];
        if (st.viscous_solves > 0) {
          auto& c = stats_.solver_counters;
          c["steps"] += 1;
          c["linear_solves"] += st.viscous_solves;
          c["linear_iterations"] += st.linear_iterations;
          c["linear_iterations_max"] = std::max<std::int64_t>(c["linear_iterations_max"], st.linear_iterations_max);
          c["unconverged_steps"] += !st.converged;
          // The first step of each run of unconverged solves is a warning; the method stops the
          // run when the run of them grows too long.
          if (!st.converged && !unconverged_before_) warn_unconverged(clock);
          unconverged_before_ = !st.converged;
        }
        bool sampled = false;
        if (s.output.probe_interval <= 0 || clock.time >= probe_samples_ * s.output.probe_interval - 1e-12) sample_probes(), sampled = true;
        if (s.output.vtk_interval > 0 && clock.time >= vtk_written_ * s.output.vtk_interval - 1e-12) write_vtk();
        if (progress && std::chrono::duration<double>(Clock::now() - last_progress).count() > 0.5) {
          last_progress = Clock::now();
          show_progress(wall(start));
        }
        if (sampled && !(ended_by_ = probe_stop()).empty()) break;
      }
    } catch (const UnstableError& e) {
      status = "unstable";
      diagnostic = e.what();
      code = 3;
      // The store holds the state of the last good step.
      write_vtp(opts_.out_dir + "/last_good.vtp", p_.store, s.domain.dim);
      std::cerr << "cfsim: the simulation went unstable: " << diagnostic << "\n  last good state: " << opts_.out_dir
                << "/last_good.vtp\n";
    }
    if (progress) std::cerr << "\n";
    if (code == 0) {
      if (p_.probes.empty() || p_.probes[0]->rows().empty() || p_.probes[0]->rows().back()[0] < clock.time) sample_probes();
      if (vtk_.entries().empty() || vtk_.entries().back().first < clock.time) write_vtk();
    }
    write_csvs();
    if (code == 0 && s.output.points) write_points();
    write_summary(status, diagnostic, wall(start));
    if (!opts_.quiet) print_lines(&Probe::final_line);
    return code;
  }

  void restore(const RunState& st) {
    vtk_written_ = st.vtk_written;
    probe_samples_ = st.probe_samples;
    wall_before_ = st.wall_before;
    stats_.dt_min = st.dt_min, stats_.dt_max = st.dt_max, stats_.limiter_steps = st.limiter_steps;
    stats_.solver_counters = st.solver_counters;
    for (size_t k = 0; k < p_.probes.size() && k < st.probe_rows.size(); ++k) p_.probes[k]->rows() = st.probe_rows[k];
    vtk_.entries() = st.vtk_entries;
  }

 private:
  double wall(Clock::time_point start) const { return wall_before_ + std::chrono::duration<double>(Clock::now() - start).count(); }

  void warn_unconverged(const MethodClock& clock) {
    constexpr std::size_t kMaxListed = 20;
    const ImplicitViscositySpec& iv = p_.scene.sph.implicit;
    ++unconverged_runs_;
    if (unconverged_runs_ > kMaxListed) return;
    std::string w = fmt::format("step {} (t = {:.6g} s): the implicit viscous solve did not reach its tolerance {:g} within {} "
                                "iterations (it went on with the last iterate; {} such steps in a row stop the run)",
                                clock.step, clock.time, iv.tolerance, iv.max_iterations, iv.max_unconverged_steps);
    if (unconverged_runs_ == kMaxListed) w += "; later ones are counted in implicit_viscosity.unconverged_steps only";
    std::cerr << (isatty(STDERR_FILENO) ? "\r\033[K" : "") << "cfsim: warning: " << w << "\n";
    p_.warnings.push_back(w);
  }

  void sample_probes() {
    const double t = p_.method->clock().time;
    for (auto& pr : p_.probes) pr->sample(p_.store, p_.method->fluid_count(), t);
    ++probe_samples_;
    if (!opts_.quiet) print_lines(&Probe::log_line);
  }
  // Probe lines go to stdout (the progress display is on stderr), whole lines, so a log keeps them.
  void print_lines(std::string (Probe::*line)() const) const {
    bool any = false;
    for (const auto& pr : p_.probes)
      if (auto l = (*pr.*line)(); !l.empty()) std::cout << (isatty(STDOUT_FILENO) && isatty(STDERR_FILENO) ? "\r\033[K" : "") << l << "\n", any = true;
    if (any) std::cout << std::flush;
  }
  // The first probe whose criterion ends the run: "<probe>: <why>".
  std::string probe_stop() const {
    for (const auto& pr : p_.probes)
      if (auto why = pr->stop_reason(); !why.empty()) return pr->name() + ": " + why;
    return {};
  }
  void write_vtk() {
    if (p_.scene.output.vtk) vtk_.write(p_.store, p_.method->clock().time);
    ++vtk_written_;
  }
  // The end state as "x y [z] r" lines, for the points region of a following run.
  void write_points() {
    const ParticleStore& st = p_.store;
    const int dim = p_.scene.domain.dim;
    const double *x = st.f64("position"), *r = st.f64("radius");
    std::string text;
    for (std::size_t i = 0; i < p_.method->fluid_count(); ++i) {
      for (int a = 0; a < dim; ++a) text += fmt::format("{:.10g} ", x[i * dim + a]);
      text += fmt::format("{:.10g}\n", r[i]);
    }
    write_file_atomic(opts_.out_dir + "/points.txt", text);
  }
  void write_csvs() {
    for (const auto& pr : p_.probes) write_file_atomic(opts_.out_dir + "/" + pr->name() + ".csv", pr->csv());
  }
  void checkpoint(double wall_now) {
    RunState st;
    st.clock = p_.method->clock();
    st.vtk_written = vtk_written_;
    st.probe_samples = probe_samples_;
    st.wall_before = wall_now;
    st.dt_min = stats_.dt_min, st.dt_max = stats_.dt_max, st.limiter_steps = stats_.limiter_steps;
    st.solver_counters = stats_.solver_counters;
    for (const auto& pr : p_.probes) st.probe_rows.push_back(pr->rows());
    st.vtk_entries = vtk_.entries();
    st.method_state = p_.method->saved_state();
    write_checkpoint(opts_.out_dir, p_.store, st);
    write_csvs();
  }
  void show_progress(double w) {
    const MethodClock& c = p_.method->clock();
    const double rate = c.time / std::max(w, 1e-9);
    const double remaining = (p_.scene.time.end - c.time) / std::max(rate, 1e-300);
    std::string extra;
    for (const auto& pr : p_.probes)
      if (auto s = pr->status(); !s.empty()) extra += "  " + s;
    std::cerr << fmt::format("\r t = {:.4f}/{:g} s  step {}  dt {:.2e} s  {:.3g} sim-s/wall-s  ETA {:.0f} s{}   ", c.time,
                             p_.scene.time.end, c.step, c.dt, rate, remaining, extra)
              << std::flush;
  }
  void write_summary(const std::string& status, const std::string& diagnostic, double wall_s) {
    const Scene& s = p_.scene;
    const MethodClock& c = p_.method->clock();
    nlohmann::json j;
    j["scene"] = s.name;
    j["scene_file"] = s.file;
    if (!s.variant.empty()) j["variant"] = s.variant;
    j["method"] = s.method;
    j["dimension"] = s.domain.dim;
    j["status"] = status;
    if (!diagnostic.empty()) j["diagnostic"] = diagnostic;
    // What ended the run: a probe's criterion, or the end time (time.end) or step limit.
    j["ended_by"] = status != "completed" ? status : !ended_by_.empty() ? ended_by_ : c.time >= s.time.end ? "time.end" : "time.max_steps";
    j["git_revision"] = kGitRevision;
    j["cfsim_version"] = kVersion;
    nlohmann::json plugins = nlohmann::json::array();
    for (const auto& rp : p_.loader->loaded())
      plugins.push_back({{"kind", to_string(rp.info.kind)}, {"name", rp.info.name}, {"version", rp.info.version}, {"library", rp.library}});
    j["plugins"] = plugins;
    const std::size_t n = p_.store.size(), nf = p_.method->fluid_count();
    j["particles"] = {{"total", n}, {"fluid", nf}, {"boundary", n - nf}};
    j["steps"] = c.step;
    j["simulated_time_s"] = c.time;
    j["wall_s"] = wall_s;
    j["threads"] = omp_get_max_threads();
    j["openmp_wait_policy"] = openmp_wait_policy();
    j["particle_steps_per_second"] = wall_s > 0 ? double(n) * double(c.step) / wall_s : 0.0;
    j["bytes_per_particle"] = p_.store.bytes_per_particle();
    j["dt_min_s"] = stats_.dt_max > 0 ? stats_.dt_min : 0.0;
    j["dt_max_s"] = stats_.dt_max;
    j["dt_limiter_steps"] = stats_.limiter_steps;
    if (const auto& c = stats_.solver_counters; !c.empty()) {
      const ImplicitViscositySpec& iv = s.sph.implicit;
      const double solves = double(c.at("linear_solves"));
      j["implicit_viscosity"] = {{"method", fmt::format("backward Euler, conjugate gradients, {} preconditioner",
                                                        to_string(iv.preconditioner))},
                                 {"preconditioner", to_string(iv.preconditioner)},
                                 {"max_unconverged_steps", iv.max_unconverged_steps},
                                 {"tolerance", iv.tolerance},
                                 {"max_iterations", iv.max_iterations},
                                 {"picard_iterations", iv.picard_iterations},
                                 {"picard_tolerance", iv.picard_tolerance},
                                 {"steps", c.at("steps")},
                                 {"linear_solves", c.at("linear_solves")},
                                 {"linear_iterations_mean", double(c.at("linear_iterations")) / solves},
                                 {"linear_iterations_max", c.at("linear_iterations_max")},
                                 {"picard_iterations_mean", solves / double(c.at("steps"))},
                                 {"unconverged_steps", c.at("unconverged_steps")}};
    }
    j["deterministic"] = s.deterministic;
    j["seed"] = s.seed;
    j["state_hash"] = fmt::format("{:016x}", state_hash(p_.store));
    nlohmann::json params = nlohmann::json::array();
    for (const auto& v : s.values) params.push_back({{"key", v.path}, {"value", v.value}, {"unit", v.unit}, {"source", v.source}});
    j["parameters"] = params;
    nlohmann::json metrics = nlohmann::json::object(), errors = nlohmann::json::array();
    for (const auto& pr : p_.probes) pr->finish(metrics, errors);
    for (const auto& [k, v] : p_.method->metrics()) metrics[k] = v;
    j["metrics"] = metrics;
    j["errors"] = errors;
    j["warnings"] = p_.warnings;
    write_file_atomic(opts_.out_dir + "/summary.json", j.dump(2) + "\n");
  }

  Prepared& p_;
  const RunOptions& opts_;
  VtkSeries vtk_;
  std::int64_t vtk_written_ = 0, probe_samples_ = 0;
  double wall_before_ = 0;
  std::string ended_by_;
  bool unconverged_before_ = false;  // the last step's solve did not converge
  std::size_t unconverged_runs_ = 0;
  RunState stats_;  // only its time-step and solver statistics are used here
};

void set_threads(const Scene& scene, int requested) {
  omp_set_dynamic(0);  // every parallel region has the full team: the per-thread slabs rely on it
  if (requested > 0) omp_set_num_threads(requested);
  else if (scene.deterministic) omp_set_num_threads(1);  // fixed count unless the user names one
}

}  // namespace

int run_scene(const std::string& scene_file, const RunOptions& opts) {
  auto p = prepare(scene_file, "", opts.overrides, opts.threads, opts.variant);
  fs::create_directories(opts.out_dir);
  // What a resumed run needs: the scene as resolved (overrides applied) and where it came from.
  // The thread count is recorded as used: the per-thread sums of a resumed run must be the same.
  nlohmann::json origin = {{"scene_file", fs::absolute(scene_file).string()},
                           {"variant", opts.variant},
                           {"threads", omp_get_max_threads()}};
  write_file_atomic(opts.out_dir + "/scene.yaml", p->scene.text + "\n");
  write_file_atomic(opts.out_dir + "/run.json", origin.dump(2) + "\n");
  Runner runner(*p, opts);
  return runner.run(false);
}

int resume_run(const std::string& dir, const RunOptions& opts_in) {
  std::ifstream origin_in(dir + "/run.json"), scene_in(dir + "/scene.yaml");
  if (!origin_in || !scene_in) throw InputError(SourceLocation{dir, 0, 0, ""}, "not a run folder: needs scene.yaml, run.json and checkpoint.bin");
  nlohmann::json origin = nlohmann::json::parse(origin_in, nullptr, false);
  if (origin.is_discarded() || !origin.contains("scene_file") || !origin.contains("threads"))
    throw InputError(SourceLocation{dir + "/run.json", 0, 0, ""}, "not a cfsim run.json (needs scene_file and threads)");
  std::stringstream text;
  text << scene_in.rdbuf();
  // Relative plugin paths and file names resolve as in the original scene file.
  RunOptions opts = opts_in;
  opts.out_dir = dir;
  if (opts.threads == 0) opts.threads = origin["threads"].get<int>();
  auto p = prepare(origin["scene_file"].get<std::string>(), text.str(), {}, opts.threads, "", true);
  p->scene.variant = origin.value("variant", "");  // scene.yaml holds the variant already applied
  // A kill while a file was being written leaves its <name>.tmp beside the intact previous file;
  // the resumed run rewrites it, so the leftover goes.
  for (const auto& f : fs::directory_iterator(dir))
    if (f.is_regular_file() && f.path().extension() == ".tmp") fs::remove(f.path());
  RunState st;
  try {
    read_checkpoint(dir, p->store, st);
  } catch (const std::runtime_error& e) {
    throw InputError(SourceLocation{dir, 0, 0, ""}, e.what());
  }
  p->method->clock() = st.clock;
  p->method->restore_state(st.method_state);
  p->method->resume(p->store);
  Runner runner(*p, opts);
  runner.restore(st);
  return runner.run(true);
}

void explain_scene(const std::string& scene_file, const Overrides& overrides, std::ostream& out, const std::string& variant) {
  auto p = prepare(scene_file, "", overrides, 0, variant, true);
  explain(*p, out);
}

void validate_scene(const std::string& scene_file, const Overrides& overrides, const std::string& variant) {
  prepare(scene_file, "", overrides, 0, variant, true);
}

}  // namespace cf
