// Structure-of-arrays particle storage. Only the fields that the method and the loaded plugins
// declare exist; each has a name, an element type, a component count (vectors are interleaved:
// x0 y0 z0 x1 ...), and flags for VTK output and checkpoints. Every particle carries a persistent
// id that survives reordering.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cf {

enum class FieldType { f64, i64, i32, u8 };
std::size_t element_size(FieldType t);
const char* to_string(FieldType t);

struct FieldDecl {
  std::string name;
  FieldType type = FieldType::f64;
  int components = 1;
  bool output = false;
  bool restart = false;
  std::string owner;  // "method", "sph", or the plugin that declared it
};

class ParticleStore {
 public:
  // Declaring a field twice with the same shape is allowed (shared by two declarers); with a
  // different shape it is an error.
  void declare(const FieldDecl& decl);
  bool has(const std::string& name) const;
  const FieldDecl& decl(const std::string& name) const;
  const std::vector<FieldDecl>& fields() const { return decls_; }

  // Allocates every declared field for n particles (zero-filled), ids 0..n-1.
  void resize(std::size_t n);
  std::size_t size() const { return n_; }

  double* f64(const std::string& name);
  const double* f64(const std::string& name) const;
  std::int32_t* i32(const std::string& name);
  const std::int32_t* i32(const std::string& name) const;
  std::uint8_t* u8(const std::string& name);
  const std::uint8_t* u8(const std::string& name) const;
  std::int64_t* ids() { return reinterpret_cast<std::int64_t*>(data_[0].data()); }
  const std::int64_t* ids() const { return reinterpret_cast<const std::int64_t*>(data_[0].data()); }

  void* raw(const std::string& name);
  const void* raw(const std::string& name) const;

  // new index k holds what old index order[k] held, for every field.
  void reorder(const std::vector<std::size_t>& order);
  // Keeps the particles at the listed indices (distinct), in that order, and drops the others; ids
  // are kept, so they may have gaps afterwards.
  void select(const std::vector<std::size_t>& keep);

  std::size_t bytes_per_particle() const;  // from the declarations
  std::size_t allocated_bytes() const;     // what the store actually holds

 private:
  std::size_t index_of(const std::string& name, FieldType expected) const;
  std::vector<FieldDecl> decls_;
  std::vector<std::vector<unsigned char>> data_;
  std::size_t n_ = 0;
};

}  // namespace cf
