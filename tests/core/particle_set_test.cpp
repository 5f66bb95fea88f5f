#include "core/particle_set.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

using namespace mpspd;

namespace {
// Field values tied to the particle's id, so any reorder can be checked.
double vel(std::int32_t id, int c) { return 10.0 * id + c; }
double pres(std::int32_t id) { return -0.5 * id; }
std::int32_t kind(std::int32_t id) { return id % 5; }

struct Sample {
  ParticleSet set{"fluid"};
  int v, p, t;
  explicit Sample(std::size_t n) {
    v = set.add_real("velocity", 3);
    p = set.add_real("pressure", 1);
    t = set.add_int("type");
    set.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t id = set.id()[i];
      set.set_position(i, {double(id), 2.0 * id, 3.0 * id});
      for (int c = 0; c < 3; ++c) set.real(v, c)[i] = vel(id, c);
      set.real(p)[i] = pres(id);
      set.integer(t)[i] = kind(id);
    }
  }
  void expect_consistent() const {
    for (std::size_t i = 0; i < set.size(); ++i) {
      const std::int32_t id = set.id()[i];
      EXPECT_EQ(set.position(i), Vec3(id, 2.0 * id, 3.0 * id)) << i;
      for (int c = 0; c < 3; ++c) EXPECT_EQ(set.real(v, c)[i], vel(id, c)) << i;
      EXPECT_EQ(set.real(p)[i], pres(id)) << i;
      EXPECT_EQ(set.integer(t)[i], kind(id)) << i;
    }
  }
};
}  // namespace

TEST(ParticleSet, FieldsRegistrationAndResize) {
  ParticleSet s("plate");
  EXPECT_EQ(s.name(), "plate");
  EXPECT_GE(s.find_real("position"), 0);
  EXPECT_GE(s.find_int("id"), 0);
  EXPECT_EQ(s.find_real("nothing"), -1);
  s.resize(4);
  const int d = s.add_real("displacement", 3);
  EXPECT_EQ(s.add_real("displacement", 3), d) << "same name and shape: the same field";
  EXPECT_THROW(s.add_real("displacement", 1), std::logic_error);
  EXPECT_EQ(s.real_field(d).ncomp, 3);
  EXPECT_EQ(s.real_field(d).flags, unsigned(kFieldDefault));
  const int scratch = s.add_real("scratch", 1, kFieldOutput);
  EXPECT_EQ(s.real_field(scratch).flags, unsigned(kFieldOutput));
  for (int c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(s.real(d, c)[i], 0.0) << "a new field starts at zero";
  s.real(d, 2)[3] = 7;
  s.resize(6);
  EXPECT_EQ(s.size(), 6u);
  EXPECT_EQ(s.owned(), 6u);
  EXPECT_EQ(s.real(d, 2)[3], 7.0);
  EXPECT_EQ(s.real(d, 2)[5], 0.0);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(s.id()[i], std::int32_t(i));
  EXPECT_EQ(s.next_id(), 6);
  EXPECT_GE(s.memory_bytes(), 6 * (3 + 3 + 1) * sizeof(double) + 6 * sizeof(std::int32_t));
}

TEST(ParticleSet, AppendGivesNewIdsAndBounds) {
  ParticleSet s;
  EXPECT_EQ(s.bounds().lo, Vec3());
  s.append({1, -2, 3});
  const std::size_t k = s.append({-4, 5, 0.5});
  EXPECT_EQ(k, 1u);
  EXPECT_EQ(s.id()[1], 1);
  EXPECT_EQ(s.position(1), Vec3(-4, 5, 0.5));
  const Aabb b = s.bounds();
  EXPECT_EQ(b.lo, Vec3(-4, -2, 0.5));
  EXPECT_EQ(b.hi, Vec3(1, 5, 3));
  s.set_next_id(100);
  s.append({0, 0, 0});
  EXPECT_EQ(s.id()[2], 100);
  EXPECT_EQ(s.next_id(), 101);
}

TEST(ParticleSet, PermuteKeepsEveryFieldConsistent) {
  Sample s(1000);
  std::vector<std::uint32_t> perm(1000);
  std::iota(perm.begin(), perm.end(), 0u);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
  s.set.permute(perm);
  for (std::size_t i = 0; i < perm.size(); ++i) ASSERT_EQ(s.set.id()[i], std::int32_t(perm[i]));
  s.expect_consistent();
  // A field registered after a permute has the right size and still follows the next one.
  const int extra = s.set.add_real("extra", 1);
  for (std::size_t i = 0; i < 1000; ++i) s.set.real(extra)[i] = s.set.id()[i];
  std::reverse(perm.begin(), perm.end());
  s.set.permute(perm);
  s.expect_consistent();
  for (std::size_t i = 0; i < 1000; ++i) EXPECT_EQ(s.set.real(extra)[i], s.set.id()[i]);
}

TEST(ParticleSet, CompactRemovesAndKeepsOrder) {
  Sample s(100);
  std::vector<std::uint8_t> keep(100);
  for (std::size_t i = 0; i < 100; ++i) keep[i] = (i % 3 != 0);
  EXPECT_EQ(s.set.compact(keep), 34u);
  ASSERT_EQ(s.set.size(), 66u);
  EXPECT_EQ(s.set.owned(), 66u);
  std::int32_t prev = -1;
  for (std::size_t i = 0; i < s.set.size(); ++i) {
    EXPECT_NE(s.set.id()[i] % 3, 0);
    EXPECT_GT(s.set.id()[i], prev) << "order preserved";
    prev = s.set.id()[i];
  }
  s.expect_consistent();
  // Ids of removed particles are never reused.
  const std::size_t k = s.set.append({0, 0, 0});
  EXPECT_EQ(s.set.id()[k], 100);
  EXPECT_EQ(s.set.compact(std::vector<std::uint8_t>(s.set.size(), 0)), 67u);
  EXPECT_EQ(s.set.size(), 0u);
}
