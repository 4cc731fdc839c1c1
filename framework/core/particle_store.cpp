#include "core/particle_store.hpp"

#include <cstring>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

namespace cf {

std::size_t element_size(FieldType t) {
  switch (t) {
    case FieldType::f64: return 8;
    case FieldType::i64: return 8;
    case FieldType::i32: return 4;
    case FieldType::u8: return 1;
  }
  return 0;
}

const char* to_string(FieldType t) {
  switch (t) {
    case FieldType::f64: return "f64";
    case FieldType::i64: return "i64";
    case FieldType::i32: return "i32";
    case FieldType::u8: return "u8";
  }
  return "?";
}

void ParticleStore::declare(const FieldDecl& decl) {
  if (decls_.empty() && decl.name != "id") {
    decls_.push_back({"id", FieldType::i64, 1, true, true, "store"});
    data_.emplace_back();
  }
  for (const auto& d : decls_) {
    if (d.name != decl.name) continue;
    if (d.type != decl.type || d.components != decl.components)
      throw std::logic_error(fmt::format("field '{}' declared by {} as {}x{} and by {} as {}x{}", d.name, d.owner,
                                         to_string(d.type), d.components, decl.owner, to_string(decl.type),
                                         decl.components));
    return;
  }
  if (n_ != 0) throw std::logic_error("fields must be declared before the store is allocated");
  decls_.push_back(decl);
  data_.emplace_back();
}

bool ParticleStore::has(const std::string& name) const {
  for (const auto& d : decls_)
    if (d.name == name) return true;
  return false;
}

const FieldDecl& ParticleStore::decl(const std::string& name) const {
  for (const auto& d : decls_)
    if (d.name == name) return d;
  throw std::logic_error("no field '" + name + "'");
}

void ParticleStore::resize(std::size_t n) {
  if (decls_.empty()) declare({"id", FieldType::i64, 1, true, true, "store"});
  n_ = n;
  for (size_t f = 0; f < decls_.size(); ++f) {
    std::vector<unsigned char> fresh(n * decls_[f].components * element_size(decls_[f].type), 0);
    data_[f].swap(fresh);  // capacity == size: allocated_bytes() is exact
  }
  std::iota(ids(), ids() + n, std::int64_t{0});
}

std::size_t ParticleStore::index_of(const std::string& name, FieldType expected) const {
  for (size_t f = 0; f < decls_.size(); ++f) {
    if (decls_[f].name != name) continue;
    if (decls_[f].type != expected)
      throw std::logic_error(fmt::format("field '{}' is {}, not {}", name, to_string(decls_[f].type), to_string(expected)));
    return f;
  }
  throw std::logic_error("no field '" + name + "' in the particle store");
}

double* ParticleStore::f64(const std::string& n) { return reinterpret_cast<double*>(data_[index_of(n, FieldType::f64)].data()); }
const double* ParticleStore::f64(const std::string& n) const { return reinterpret_cast<const double*>(data_[index_of(n, FieldType::f64)].data()); }
std::int32_t* ParticleStore::i32(const std::string& n) { return reinterpret_cast<std::int32_t*>(data_[index_of(n, FieldType::i32)].data()); }
const std::int32_t* ParticleStore::i32(const std::string& n) const { return reinterpret_cast<const std::int32_t*>(data_[index_of(n, FieldType::i32)].data()); }
std::uint8_t* ParticleStore::u8(const std::string& n) { return data_[index_of(n, FieldType::u8)].data(); }
const std::uint8_t* ParticleStore::u8(const std::string& n) const { return data_[index_of(n, FieldType::u8)].data(); }

void* ParticleStore::raw(const std::string& name) {
  for (size_t f = 0; f < decls_.size(); ++f)
    if (decls_[f].name == name) return data_[f].data();
  throw std::logic_error("no field '" + name + "'");
}
const void* ParticleStore::raw(const std::string& name) const { return const_cast<ParticleStore*>(this)->raw(name); }

void ParticleStore::reorder(const std::vector<std::size_t>& order) {
  if (order.size() != n_) throw std::logic_error("reorder: permutation has the wrong size");
  for (size_t f = 0; f < decls_.size(); ++f) {
    const size_t stride = decls_[f].components * element_size(decls_[f].type);
    std::vector<unsigned char> tmp(data_[f].size());  // exact size keeps allocated_bytes() exact
    const unsigned char* src = data_[f].data();
    unsigned char* dst = tmp.data();
    // In parallel: a sort moves every field of every particle.
#pragma omp parallel for schedule(static)
    for (size_t k = 0; k < n_; ++k) std::memcpy(dst + k * stride, src + order[k] * stride, stride);
    data_[f].swap(tmp);
  }
}

void ParticleStore::select(const std::vector<std::size_t>& keep) {
  for (std::size_t k : keep)
    if (k >= n_) throw std::logic_error("select: index beyond the store");
  for (size_t f = 0; f < decls_.size(); ++f) {
    const size_t stride = decls_[f].components * element_size(decls_[f].type);
    std::vector<unsigned char> tmp(keep.size() * stride);
    for (size_t k = 0; k < keep.size(); ++k) std::memcpy(tmp.data() + k * stride, data_[f].data() + keep[k] * stride, stride);
    data_[f].swap(tmp);
  }
  n_ = keep.size();
}

std::size_t ParticleStore::bytes_per_particle() const {
  std::size_t b = 0;
  for (const auto& d : decls_) b += d.components * element_size(d.type);
  return b;
}

std::size_t ParticleStore::allocated_bytes() const {
  std::size_t b = 0;
  for (const auto& v : data_) b += v.capacity();
  return b;
}

}  // namespace cf
