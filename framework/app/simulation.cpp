#include "app/simulation.hpp"

#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "app/wait_policy.hpp"
#include "core/errors.hpp"
#include "core/log.hpp"
#include "core/particle_store.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/vtk_writer.hpp"
#include "methods/registry.hpp"
#include "plugin/registry.hpp"
#include "probes/probes.hpp"
#include "version.hpp"

namespace cf {
namespace fs = std::filesystem;
namespace {

using Clock = std::chrono::steady_clock;

struct AssembledRun {
  std::unique_ptr<PluginLoader> loader;
  std::unique_ptr<const RunModel> model;
  std::unique_ptr<Method> method;
  ParticleStore store;
  std::vector<std::unique_ptr<Probe>> probes;
  std::vector<std::string> warnings;  // printed at the start, recorded in summary.json
};

void set_threads(const Scene& scene, int requested);

// threads: as RunOptions::threads; set before the method's set-up, which may run a settle stage.
// `text`: the scene as a resumed run saved it (variant applied; `variant_label` names it), else read
// from `file` with `variant` applied.
// The scene's description, its run model, probes and method: every check that needs no particles,
// so that a scene with an input error makes no output folder.
std::unique_ptr<AssembledRun> resolve(const std::string& file, const std::string& text, const Overrides& overrides, int threads,
                                      const std::string& variant = "", const std::string& variant_label = "") {
  auto p = std::make_unique<AssembledRun>();
  Scene scene = text.empty() ? parse_scene_file(file, overrides, variant) : parse_scene_text(text, file, overrides);
  if (!variant_label.empty()) scene.variant = variant_label;
  set_threads(scene, threads);
  p->loader = std::make_unique<PluginLoader>(PluginLoader::search_path(scene.plugin_paths));
  p->model = std::make_unique<const RunModel>(std::move(scene), *p->loader);
  p->probes = make_probes(*p->model);
  p->method = find_method(p->model->scene().method).make(*p->model);
  return p;
}

// The particles: the method's set-up, which may run a stage of its own (a settle stage).
void set_up(AssembledRun& p, bool skip_stages) {
  if (skip_stages) p.method->skip_set_up_stages();
  p.method->setup(p.store);
  for (const auto& pr : p.probes) pr->check_fields(p.store);
  p.warnings = p.method->warnings();
}

std::unique_ptr<AssembledRun> assemble(const std::string& file, const Overrides& overrides, const std::string& variant) {
  auto p = resolve(file, "", overrides, 0, variant);
  set_up(*p, true);
  return p;
}

std::string human_bytes(double b) {
  if (b >= 1 << 20) return fmt::format("{:.1f} MiB", b / (1 << 20));
  if (b >= 1 << 10) return fmt::format("{:.1f} KiB", b / (1 << 10));
  return fmt::format("{:.0f} B", b);
}

void explain(const AssembledRun& p, std::ostream& out) {
  const Scene& s = p.model->scene();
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
  const double held = double(p.store.allocated_bytes() + p.method->auxiliary_bytes());
  std::string parts;
  for (const auto& [part, bytes] : p.method->memory_parts()) parts += fmt::format(", {} {}", part, human_bytes(double(bytes)));
  out << fmt::format("particle store: {} allocated{}; in all {:.0f} B per particle at the start (summary.json gives them at "
                     "the end)\n",
                     human_bytes(double(p.store.allocated_bytes())), parts, p.store.size() ? held / double(p.store.size()) : 0.0);
  out << "resolved values (SI):\n";
  for (const auto& v : p.model->values()) out << fmt::format("  {:<40} = {:<12g} {:<8} [{}]\n", v.path, v.value, v.unit, v.source);
}

class Runner {
 public:
  Runner(AssembledRun& p, const RunOptions& opts) : p_(p), opts_(opts), vtk_(opts.out_dir, "particles", p.model->scene().domain.dim) {}

  int run(bool resumed) {
    const Scene& s = p_.model->scene();
    auto start = Clock::now();
    auto last_ckpt = start, last_progress = start;
    const bool progress = !opts_.quiet && isatty(STDERR_FILENO);
    MethodClock& clock = p_.method->clock();
    logger().info("{} {} ({}, {}D, {} particles, {} thread{}) into {}", resumed ? "resuming" : "running", s.name, s.method,
                  s.domain.dim, p_.store.size(), omp_get_max_threads(), omp_get_max_threads() > 1 ? "s" : "", opts_.out_dir);
    if (!resumed) {
      sample_probes();
      write_vtk();
    }
    for (const auto& w : p_.warnings) logger().warn(w);
    std::string status = "completed", diagnostic;
    int code = 0;
    try {
      while (clock.time < s.time.end && (s.time.max_steps == 0 || clock.step < s.time.max_steps)) {
        p_.method->begin_step(p_.store);
        if (s.output.checkpoint_interval > 0 &&
            std::chrono::duration<double>(Clock::now() - last_ckpt).count() >= s.output.checkpoint_interval) {
          checkpoint(wall(start));
          last_ckpt = Clock::now();
        }
        StepStats st = p_.method->advance(p_.store);
        if (st.limiter != "end") stats_.dt_min = std::min(stats_.dt_min, st.dt), stats_.dt_max = std::max(stats_.dt_max, st.dt);
        ++stats_.limiter_steps[st.limiter];
        for (auto& w : st.warnings) logger().warn(w), p_.warnings.push_back(std::move(w));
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
      logger().error("the simulation went unstable: {}\n  last good state: {}/last_good.vtp", diagnostic, opts_.out_dir);
    }
    if (progress && progress_line_showing()) std::cerr << "\n";
    set_progress_line_showing(false);
    if (code == 0) {
      if (p_.probes.empty() || p_.probes[0]->rows().empty() || p_.probes[0]->rows().back()[0] < clock.time) sample_probes();
      if (vtk_.entries().empty() || vtk_.entries().back().first < clock.time) write_vtk();
    }
    write_csvs();
    if (code == 0 && s.output.points) write_points();
    write_summary(status, diagnostic, wall(start));
    print_lines(&Probe::final_line);
    return code;
  }

  void restore(const RunState& st) {
    vtk_written_ = st.vtk_written;
    probe_samples_ = st.probe_samples;
    wall_before_ = st.wall_before;
    stats_.dt_min = st.dt_min, stats_.dt_max = st.dt_max, stats_.limiter_steps = st.limiter_steps;
    for (size_t k = 0; k < p_.probes.size() && k < st.probe_rows.size(); ++k) p_.probes[k]->rows() = st.probe_rows[k];
    vtk_.entries() = st.vtk_entries;
  }

 private:
  double wall(Clock::time_point start) const { return wall_before_ + std::chrono::duration<double>(Clock::now() - start).count(); }

  void sample_probes() {
    const double t = p_.method->clock().time;
    for (auto& pr : p_.probes) pr->sample(p_.store, p_.method->material_particle_count(), t);
    ++probe_samples_;
    print_lines(&Probe::log_line);
  }
  // Probe lines are info messages: on stdout as they are (the progress display is on stderr), and in
  // cfsim.log.
  void print_lines(std::string (Probe::*line)() const) const {
    for (const auto& pr : p_.probes)
      if (auto l = (*pr.*line)(); !l.empty()) logger().info(l);
  }
  // The first probe whose criterion ends the run: "<probe>: <why>".
  std::string probe_stop() const {
    for (const auto& pr : p_.probes)
      if (auto why = pr->stop_reason(); !why.empty()) return pr->name() + ": " + why;
    return {};
  }
  void write_vtk() {
    if (p_.model->scene().output.vtk) vtk_.write(p_.store, p_.method->clock().time);
    ++vtk_written_;
  }
  // The end state as "x y [z] r" lines, for the points region of a following run.
  void write_points() {
    const ParticleStore& st = p_.store;
    const int dim = p_.model->scene().domain.dim;
    const double *x = st.f64("position"), *r = st.f64("radius");
    std::string text;
    for (std::size_t i = 0; i < p_.method->material_particle_count(); ++i) {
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
    st.method_counters = p_.method->counters();
    for (const auto& pr : p_.probes) st.probe_rows.push_back(pr->rows());
    st.vtk_entries = vtk_.entries();
    st.method_state = p_.method->saved_state();
    st.method_arrays = p_.method->saved_arrays();
    write_checkpoint(opts_.out_dir, p_.store, st);
    write_csvs();
    logger().debug("checkpoint at step {} (t = {:.6g} s) in {}", st.clock.step, st.clock.time, opts_.out_dir);
  }
  void show_progress(double w) {
    const MethodClock& c = p_.method->clock();
    const double rate = c.time / std::max(w, 1e-9);
    const double remaining = (p_.model->scene().time.end - c.time) / std::max(rate, 1e-300);
    std::string extra;
    for (const auto& pr : p_.probes)
      if (auto s = pr->status(); !s.empty()) extra += "  " + s;
    std::cerr << fmt::format("\r t = {:.4f}/{:g} s  step {}  dt {:.2e} s  {:.3g} sim-s/wall-s  ETA {:.0f} s{}   ", c.time,
                             p_.model->scene().time.end, c.step, c.dt, rate, remaining, extra)
              << std::flush;
    set_progress_line_showing(true);
  }
  void write_summary(const std::string& status, const std::string& diagnostic, double wall_s) {
    const Scene& s = p_.model->scene();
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
    j["instruction_set"] = kInstructionSet;
    j["cfsim_version"] = kVersion;
    nlohmann::json plugins = nlohmann::json::array();
    for (const auto& rp : p_.loader->loaded())
      plugins.push_back({{"kind", to_string(rp.info.kind)}, {"name", rp.info.name}, {"version", rp.info.version}, {"library", rp.library}});
    j["plugins"] = plugins;
    const std::size_t n = p_.store.size();
    j["particles"] = {{"total", n}};
    for (const auto& [kind, count] : p_.method->particle_counts()) j["particles"][kind] = count;
    j["steps"] = c.step;
    j["simulated_time_s"] = c.time;
    j["wall_s"] = wall_s;
    j["threads"] = omp_get_max_threads();
    j["openmp_wait_policy"] = openmp_wait_policy();
    j["particle_steps_per_second"] = wall_s > 0 ? double(n) * double(c.step) / wall_s : 0.0;
    j["bytes_per_particle"] = p_.store.bytes_per_particle();
    // Everything the run holds per particle at its end: the store as allocated, the neighbour lists,
    // the per-thread sums and the method's other state (DEM contacts).
    j["total_bytes_per_particle"] =
        n > 0 ? double(p_.store.allocated_bytes() + p_.method->auxiliary_bytes()) / double(n) : 0.0;
    nlohmann::json parts = {{"particle store", n > 0 ? double(p_.store.allocated_bytes()) / double(n) : 0.0}};
    for (const auto& [part, bytes] : p_.method->memory_parts()) parts[part] = n > 0 ? double(bytes) / double(n) : 0.0;
    j["bytes_per_particle_by_part"] = parts;
    j["dt_min_s"] = stats_.dt_max > 0 ? stats_.dt_min : 0.0;
    j["dt_max_s"] = stats_.dt_max;
    j["dt_limiter_steps"] = stats_.limiter_steps;
    p_.method->report(j);
    j["deterministic"] = s.deterministic;
    j["seed"] = s.seed;
    j["state_hash"] = fmt::format("{:016x}", state_hash(p_.store, p_.method->saved_arrays()));
    nlohmann::json params = nlohmann::json::array();
    for (const auto& v : p_.model->values()) params.push_back({{"key", v.path}, {"value", v.value}, {"unit", v.unit}, {"source", v.source}});
    j["parameters"] = params;
    nlohmann::json metrics = nlohmann::json::object(), errors = nlohmann::json::array();
    for (const auto& pr : p_.probes) pr->finish(metrics, errors);
    for (const auto& [k, v] : p_.method->metrics()) metrics[k] = v;
    j["metrics"] = metrics;
    j["errors"] = errors;
    j["warnings"] = p_.warnings;
    write_file_atomic(opts_.out_dir + "/summary.json", j.dump(2) + "\n");
  }

  AssembledRun& p_;
  const RunOptions& opts_;
  VtkSeries vtk_;
  std::int64_t vtk_written_ = 0, probe_samples_ = 0;
  double wall_before_ = 0;
  std::string ended_by_;
  RunState stats_;  // only its time-step statistics are used here
};

void set_threads(const Scene& scene, int requested) {
  omp_set_dynamic(0);  // every parallel region has the full team: the per-thread slabs rely on it
  if (requested > 0) omp_set_num_threads(requested);
  else if (scene.deterministic) omp_set_num_threads(1);  // fixed count unless the user names one
}

// Loads the checkpoint into the set-up run and runs on from it.
int continue_run(AssembledRun& p, const RunOptions& opts, const std::string& dir) {
  // A kill while a file was being written leaves its <name>.tmp beside the intact previous file;
  // the resumed run rewrites it, so the leftover goes.
  for (const auto& f : fs::directory_iterator(dir))
    if (f.is_regular_file() && f.path().extension() == ".tmp") fs::remove(f.path());
  RunState st;
  try {
    read_checkpoint(dir, p.store, st);
  } catch (const std::runtime_error& e) {
    throw InputError(SourceLocation{dir, 0, 0, ""}, e.what());
  }
  p.method->clock() = st.clock;
  p.method->restore_state(st.method_state);
  p.method->restore_arrays(st.method_arrays);
  p.method->restore_counters(st.method_counters);
  p.method->resume(p.store);
  Runner runner(p, opts);
  runner.restore(st);
  return runner.run(true);
}

}  // namespace

int run_scene(const std::string& scene_file, const RunOptions& opts) {
  auto p = resolve(scene_file, "", opts.overrides, opts.threads, opts.variant);
  fs::create_directories(opts.out_dir);
  LogFile log(opts.out_dir + "/cfsim.log");
  return log.recording_errors([&] {
    set_up(*p, false);
    // What a resumed run needs: the scene as resolved (overrides applied) and where it came from.
    // The thread count is recorded as used: the per-thread sums of a resumed run must be the same.
    nlohmann::json origin = {{"scene_file", fs::absolute(scene_file).string()},
                             {"variant", opts.variant},
                             {"threads", omp_get_max_threads()}};
    write_file_atomic(opts.out_dir + "/scene.yaml", p->model->scene().text + "\n");
    write_file_atomic(opts.out_dir + "/run.json", origin.dump(2) + "\n");
    Runner runner(*p, opts);
    return runner.run(false);
  });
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
  LogFile log(dir + "/cfsim.log", LogFile::Mode::append);
  return log.recording_errors([&] {
    // scene.yaml holds the variant already applied.
    auto p = resolve(origin["scene_file"].get<std::string>(), text.str(), {}, opts.threads, "", origin.value("variant", ""));
    set_up(*p, true);
    return continue_run(*p, opts, dir);
  });
}


void explain_scene(const std::string& scene_file, const Overrides& overrides, std::ostream& out, const std::string& variant) {
  auto p = assemble(scene_file, overrides, variant);
  explain(*p, out);
}

void validate_scene(const std::string& scene_file, const Overrides& overrides, const std::string& variant) {
  assemble(scene_file, overrides, variant);
}

}  // namespace cf
