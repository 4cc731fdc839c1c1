// Particle store: declared fields, allocation, persistent ids, reordering.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/particle_store.hpp"

namespace {

using cf::FieldDecl;
using cf::FieldType;
using cf::ParticleStore;

// Value a field holds for the particle with persistent id `id`, component `c`.
double f64_value(std::int64_t id, int c, double base) { return base + 10.0 * id + c + 0.25; }

void declare_mixed(ParticleStore& s) {
  s.declare({"x", FieldType::f64, 3, true, true, "method"});
  s.declare({"rho", FieldType::f64, 1, true, true, "sph"});
  s.declare({"material", FieldType::i32, 1, true, false, "method"});
  s.declare({"flags", FieldType::u8, 2, false, false, "method"});
  s.declare({"contacts", FieldType::i64, 1, false, true, "dem"});
}

TEST(ParticleStore, ElementSizes) {
  EXPECT_EQ(cf::element_size(FieldType::f64), 8u);
  EXPECT_EQ(cf::element_size(FieldType::i64), 8u);
  EXPECT_EQ(cf::element_size(FieldType::i32), 4u);
  EXPECT_EQ(cf::element_size(FieldType::u8), 1u);
}

TEST(ParticleStore, DeclareResizeAndBytes) {
  ParticleStore s;
  declare_mixed(s);
  // The id field is added implicitly, first.
  ASSERT_EQ(s.fields().size(), 6u);
  EXPECT_EQ(s.fields()[0].name, "id");
  EXPECT_TRUE(s.has("rho"));
  EXPECT_FALSE(s.has("velocity"));
  EXPECT_EQ(s.decl("x").components, 3);
  EXPECT_EQ(s.decl("flags").type, FieldType::u8);
  // id 8 + x 24 + rho 8 + material 4 + flags 2 + contacts 8
  EXPECT_EQ(s.bytes_per_particle(), 54u);

  for (std::size_t n : {0u, 1u, 7u, 1000u}) {
    s.resize(n);
    EXPECT_EQ(s.size(), n);
    EXPECT_EQ(s.allocated_bytes(), n * s.bytes_per_particle()) << "n = " << n;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(s.ids()[i], static_cast<std::int64_t>(i));
      ASSERT_EQ(s.f64("rho")[i], 0.0);  // zero-filled
      ASSERT_EQ(s.i32("material")[i], 0);
    }
  }
}

TEST(ParticleStore, ReorderFollowsIds) {
  ParticleStore s;
  declare_mixed(s);
  const std::size_t n = 257;
  s.resize(n);
  const std::size_t bytes = s.allocated_bytes();
  ASSERT_EQ(bytes, n * s.bytes_per_particle());

  auto fill = [&] {
    const std::int64_t* id = s.ids();
    double* x = s.f64("x");
    double* rho = s.f64("rho");
    std::int32_t* mat = s.i32("material");
    std::uint8_t* flags = s.u8("flags");
    auto* contacts = static_cast<std::int64_t*>(s.raw("contacts"));
    for (std::size_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) x[3 * i + c] = f64_value(id[i], c, 0);
      rho[i] = f64_value(id[i], 0, 1000);
      mat[i] = static_cast<std::int32_t>(id[i] % 5) - 2;
      flags[2 * i] = static_cast<std::uint8_t>(id[i] % 251);
      flags[2 * i + 1] = static_cast<std::uint8_t>((id[i] * 7) % 253);
      contacts[i] = -3 * id[i] - 1;
    }
  };
  auto check = [&] {
    const ParticleStore& cs = s;
    const std::int64_t* id = cs.ids();
    const double* x = cs.f64("x");
    const double* rho = cs.f64("rho");
    const std::int32_t* mat = cs.i32("material");
    const std::uint8_t* flags = cs.u8("flags");
    const auto* contacts = static_cast<const std::int64_t*>(cs.raw("contacts"));
    std::vector<bool> seen(n, false);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_GE(id[i], 0);
      ASSERT_LT(id[i], static_cast<std::int64_t>(n));
      ASSERT_FALSE(seen[id[i]]) << "id " << id[i] << " twice";
      seen[id[i]] = true;
      for (int c = 0; c < 3; ++c) ASSERT_EQ(x[3 * i + c], f64_value(id[i], c, 0)) << "i=" << i << " c=" << c;
      ASSERT_EQ(rho[i], f64_value(id[i], 0, 1000));
      ASSERT_EQ(mat[i], static_cast<std::int32_t>(id[i] % 5) - 2);
      ASSERT_EQ(flags[2 * i], static_cast<std::uint8_t>(id[i] % 251));
      ASSERT_EQ(flags[2 * i + 1], static_cast<std::uint8_t>((id[i] * 7) % 253));
      ASSERT_EQ(contacts[i], -3 * id[i] - 1);
    }
  };
  fill();
  check();

  std::mt19937 rng(12345);
  std::vector<std::int64_t> before(s.ids(), s.ids() + n);
  for (int round = 0; round < 3; ++round) {
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::shuffle(order.begin(), order.end(), rng);
    s.reorder(order);
    // New index k holds what old index order[k] held.
    for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(s.ids()[k], before[order[k]]);
    before.assign(s.ids(), s.ids() + n);
    check();
    EXPECT_EQ(s.allocated_bytes(), bytes);
  }
  // The identity reorder changes nothing.
  std::vector<std::size_t> identity(n);
  std::iota(identity.begin(), identity.end(), std::size_t{0});
  s.reorder(identity);
  for (std::size_t k = 0; k < n; ++k) ASSERT_EQ(s.ids()[k], before[k]);
  check();
}

TEST(ParticleStore, ReorderWrongSizeThrows) {
  ParticleStore s;
  s.declare({"rho", FieldType::f64, 1, false, false, "test"});
  s.resize(4);
  EXPECT_THROW(s.reorder({0, 1, 2}), std::logic_error);
}

TEST(ParticleStore, RedeclarationSameShapeIsSharedOtherShapeThrows) {
  ParticleStore s;
  s.declare({"v", FieldType::f64, 3, true, true, "method"});
  EXPECT_NO_THROW(s.declare({"v", FieldType::f64, 3, false, false, "plugin_a"}));
  EXPECT_EQ(s.fields().size(), 2u);  // id + v, not duplicated
  EXPECT_THROW(s.declare({"v", FieldType::f64, 2, false, false, "plugin_b"}), std::logic_error);
  EXPECT_THROW(s.declare({"v", FieldType::i32, 3, false, false, "plugin_b"}), std::logic_error);
  try {
    s.declare({"v", FieldType::f64, 1, false, false, "plugin_c"});
    ADD_FAILURE() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    std::string msg = e.what();
    EXPECT_NE(msg.find("'v'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("plugin_c"), std::string::npos) << msg;
    EXPECT_NE(msg.find("method"), std::string::npos) << msg;
  }
  EXPECT_EQ(s.fields().size(), 2u);
}

TEST(ParticleStore, WrongTypeAndMissingFieldThrow) {
  ParticleStore s;
  s.declare({"rho", FieldType::f64, 1, false, false, "test"});
  s.declare({"material", FieldType::i32, 1, false, false, "test"});
  s.resize(3);
  EXPECT_THROW(s.i32("rho"), std::logic_error);
  EXPECT_THROW(s.f64("material"), std::logic_error);
  EXPECT_THROW(s.u8("material"), std::logic_error);
  EXPECT_THROW(s.f64("pressure"), std::logic_error);
  EXPECT_THROW(s.raw("pressure"), std::logic_error);
  EXPECT_THROW(s.decl("pressure"), std::logic_error);
  // New fields cannot appear once the store is allocated.
  EXPECT_THROW(s.declare({"pressure", FieldType::f64, 1, false, false, "test"}), std::logic_error);
}

TEST(ParticleStore, ResizeWithoutFieldsHasIdsOnly) {
  ParticleStore s;
  s.resize(5);
  EXPECT_EQ(s.bytes_per_particle(), 8u);
  EXPECT_EQ(s.allocated_bytes(), 40u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.ids()[i], i);
}

}  // namespace
