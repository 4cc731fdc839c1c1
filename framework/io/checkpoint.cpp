#include "io/checkpoint.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace cf {
namespace {

constexpr char kMagic[8] = {'C', 'F', 'S', 'I', 'M', 'C', 'K', '4'};  // 4: method arrays

class Writer {
 public:
  template <class T>
  void put(const T& v) {
    buf_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void bytes(const void* p, std::size_t n) { buf_.append(static_cast<const char*>(p), n); }
  void str(const std::string& s) {
    put<std::uint64_t>(s.size());
    buf_ += s;
  }
  const std::string& data() const { return buf_; }

 private:
  std::string buf_;
};

class Reader {
 public:
  explicit Reader(const std::string& d) : buf_(d.begin(), d.end()) {}
  template <class T>
  T get() {
    T v{};
    bytes(&v, sizeof(T));
    return v;
  }
  void bytes(void* p, std::size_t n) {
    if (pos_ + n > buf_.size()) throw std::runtime_error("checkpoint is truncated");
    std::copy_n(buf_.data() + pos_, n, static_cast<char*>(p));
    pos_ += n;
  }
  std::string str() {
    auto n = get<std::uint64_t>();
    std::string s(n, '\0');
    bytes(s.data(), n);
    return s;
  }

 private:
  std::vector<char> buf_;
  std::size_t pos_ = 0;
};

std::size_t field_bytes(const FieldDecl& d, std::size_t n) { return n * d.components * element_size(d.type); }

}  // namespace

void write_checkpoint(const std::string& dir, const ParticleStore& store, const RunState& st) {
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.put(st.clock.time), w.put(st.clock.dt), w.put(st.clock.step);
  w.put(st.vtk_written), w.put(st.probe_samples), w.put(st.wall_before);
  w.put(st.dt_min), w.put(st.dt_max);
  w.put<std::uint64_t>(st.limiter_steps.size());
  for (const auto& [k, v] : st.limiter_steps) w.str(k), w.put<std::int64_t>(v);
  w.put<std::uint64_t>(st.method_counters.size());
  for (const auto& [k, v] : st.method_counters) w.str(k), w.put<std::int64_t>(v);
  w.put<std::uint64_t>(store.size());
  std::uint64_t nfields = 0;
  for (const auto& d : store.fields()) nfields += d.restart;
  w.put(nfields);
  for (const auto& d : store.fields()) {
    if (!d.restart) continue;
    w.str(d.name);
    w.put<std::int32_t>(static_cast<std::int32_t>(d.type));
    w.put<std::int32_t>(d.components);
    w.bytes(store.raw(d.name), field_bytes(d, store.size()));
  }
  w.put<std::uint64_t>(st.probe_rows.size());
  for (const auto& rows : st.probe_rows) {
    w.put<std::uint64_t>(rows.size());
    for (const auto& r : rows) {
      w.put<std::uint64_t>(r.size());
      w.bytes(r.data(), r.size() * sizeof(double));
    }
  }
  w.put<std::uint64_t>(st.vtk_entries.size());
  for (const auto& [t, f] : st.vtk_entries) w.put(t), w.str(f);
  w.put<std::uint64_t>(st.method_state.size());
  for (const auto& [k, v] : st.method_state) w.str(k), w.put(v);
  w.put<std::uint64_t>(st.method_arrays.size());
  for (const auto& [k, v] : st.method_arrays) w.str(k), w.str(v);
  // The new checkpoint is complete on disk before the current one becomes the previous one: a kill
  // at any moment leaves at least one whole checkpoint.
  const std::string path = dir + "/checkpoint.bin", fresh = dir + "/checkpoint.new.bin";
  write_file_atomic(fresh, w.data());
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) std::filesystem::rename(path, dir + "/checkpoint.prev.bin", ec);
  std::filesystem::rename(fresh, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + fresh + " to " + path + ": " + ec.message());
}

void read_checkpoint(const std::string& dir, ParticleStore& store, RunState& st) {
  // A kill between the two renames of write_checkpoint leaves only the previous checkpoint.
  std::string path = dir + "/checkpoint.bin";
  if (!std::filesystem::exists(path)) path = dir + "/checkpoint.prev.bin";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("no checkpoint in " + dir + " (expected checkpoint.bin)");
  std::stringstream ss;
  ss << in.rdbuf();
  Reader r(ss.str());
  char magic[8];
  r.bytes(magic, 8);
  if (std::memcmp(magic, kMagic, 7) != 0) throw std::runtime_error(path + " is not a cfsim checkpoint");
  if (magic[7] != kMagic[7])
    throw std::runtime_error(fmt::format("{} is a checkpoint of format {}, this cfsim reads format {}: resume it with the build "
                                         "that wrote it, or run the scene again",
                                         path, magic[7], kMagic[7]));
  st.clock.time = r.get<double>(), st.clock.dt = r.get<double>(), st.clock.step = r.get<std::int64_t>();
  st.vtk_written = r.get<std::int64_t>(), st.probe_samples = r.get<std::int64_t>(), st.wall_before = r.get<double>();
  st.dt_min = r.get<double>(), st.dt_max = r.get<double>();
  st.limiter_steps.clear();
  for (auto k = r.get<std::uint64_t>(); k > 0; --k) {
    std::string name = r.str();
    st.limiter_steps[name] = r.get<std::int64_t>();
  }
  st.method_counters.clear();
  for (auto k = r.get<std::uint64_t>(); k > 0; --k) {
    std::string name = r.str();
    st.method_counters[name] = r.get<std::int64_t>();
  }
  const auto n = r.get<std::uint64_t>();
  store.resize(n);
  const auto nfields = r.get<std::uint64_t>();
  for (std::uint64_t f = 0; f < nfields; ++f) {
    std::string name = r.str();
    auto type = static_cast<FieldType>(r.get<std::int32_t>());
    int comps = r.get<std::int32_t>();
    if (!store.has(name)) throw std::runtime_error(fmt::format("checkpoint field '{}' is not part of this scene", name));
    const FieldDecl& d = store.decl(name);
    if (d.type != type || d.components != comps)
      throw std::runtime_error(fmt::format("checkpoint field '{}' has another shape than this scene's", name));
    r.bytes(store.raw(name), field_bytes(d, n));
  }
  st.probe_rows.resize(r.get<std::uint64_t>());
  for (auto& rows : st.probe_rows) {
    rows.resize(r.get<std::uint64_t>());
    for (auto& row : rows) {
      row.resize(r.get<std::uint64_t>());
      r.bytes(row.data(), row.size() * sizeof(double));
    }
  }
  st.vtk_entries.resize(r.get<std::uint64_t>());
  for (auto& [t, f] : st.vtk_entries) t = r.get<double>(), f = r.str();
  st.method_state.clear();
  for (auto k = r.get<std::uint64_t>(); k > 0; --k) {
    std::string name = r.str();
    st.method_state[name] = r.get<double>();
  }
  st.method_arrays.clear();
  for (auto k = r.get<std::uint64_t>(); k > 0; --k) {
    std::string name = r.str();
    st.method_arrays[name] = r.str();
  }
}

std::uint64_t state_hash(const ParticleStore& store, const std::map<std::string, std::string>& method_arrays) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto& d : store.fields()) {
    if (!d.restart) continue;
    const auto* p = static_cast<const unsigned char*>(store.raw(d.name));
    for (std::size_t k = 0, n = field_bytes(d, store.size()); k < n; ++k) h = (h ^ p[k]) * 1099511628211ull;
  }
  for (const auto& [name, bytes] : method_arrays)
    for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

}  // namespace cf
