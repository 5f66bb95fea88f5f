#include "io/checkpoint.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "core/error.hpp"
#include "temp_dir.hpp"

using namespace mpspd;

namespace {

// A set with awkward values (negative zero, denormals, NaN payloads survive only bit-exact copies).
ParticleSet make_fluid(std::size_t n) {
  ParticleSet s("fluid");
  const int v = s.add_real("velocity", 3);
  const int p = s.add_real("pressure", 1);
  const int scratch = s.add_real("scratch", 1, kFieldOutput);  // not in checkpoints
  const int type = s.add_int("type");
  s.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.set_position(i, {0.1 * i, std::sin(double(i)), -1.0 / (i + 3)});
    for (int c = 0; c < 3; ++c) s.real(v, c)[i] = std::pow(-1.7, double(i % 7)) * (c + 1) / 3.0;
    s.real(p)[i] = i == 0 ? -0.0 : (i == 1 ? std::numeric_limits<double>::denorm_min() : 1e5 / (i + 1));
    s.real(scratch)[i] = 42;
    s.integer(type)[i] = int(i % 3) - 1;
  }
  s.set_next_id(std::int32_t(n + 17));
  return s;
}

bool bit_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(Checkpoint, RoundTripIsBitExact) {
  test::TempDir dir;
  const auto path = dir.file("run.ckpt");
  ParticleSet fluid = make_fluid(101);
  ParticleSet plate("plate");
  plate.add_real("displacement", 3);
  plate.resize(7);

  io::CheckpointData out;
  out.header.time = 0.123456789012345678;
  out.header.step = 9876543210LL;
  out.header.next_output_time = 0.125;
  out.header.output_index = 42;
  out.header.case_text = "name: test\nspacing: 0.01\n";
  out.add_set(fluid);
  out.add_set(plate);
  out.blobs["pd.bonds"] = std::string("\0\x01\x02 binary\xff", 12);
  out.blobs["empty"] = "";
  out.write(path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));

  const auto in = io::CheckpointData::read(path);
  EXPECT_TRUE(bit_equal(in.header.time, out.header.time));
  EXPECT_EQ(in.header.step, out.header.step);
  EXPECT_EQ(in.header.next_output_time, 0.125);
  EXPECT_EQ(in.header.output_index, 42);
  EXPECT_EQ(in.header.case_text, out.header.case_text);
  EXPECT_EQ(in.blobs, out.blobs);

  ParticleSet back = make_fluid(3);  // same fields, other size and values
  in.restore_set(back);
  ASSERT_EQ(back.size(), fluid.size());
  EXPECT_EQ(back.owned(), fluid.size());
  EXPECT_EQ(back.next_id(), fluid.next_id());
  for (int f = 0; f < fluid.real_count(); ++f) {
    const auto& a = fluid.real_field(f);
    const auto& b = back.real_field(back.find_real(a.name));
    for (int c = 0; c < a.ncomp; ++c)
      for (std::size_t i = 0; i < fluid.size(); ++i) {
        if (a.flags & kFieldCheckpoint)
          EXPECT_TRUE(bit_equal(a.comp[c][i], b.comp[c][i])) << a.name << "[" << c << "][" << i << "]";
        else
          EXPECT_EQ(b.comp[c][i], i < 3 ? 42.0 : 0.0) << "non-checkpoint field " << a.name << " kept or zeroed";
      }
  }
  for (int f = 0; f < fluid.int_count(); ++f) {
    const auto& a = fluid.int_field(f);
    EXPECT_EQ(a.data, back.int_field(back.find_int(a.name)).data) << a.name;
  }
  ParticleSet plate_back("plate");
  plate_back.add_real("displacement", 3);
  in.restore_set(plate_back);
  EXPECT_EQ(plate_back.size(), 7u);
}

TEST(Checkpoint, MissingSetOrFieldIsARunError) {
  test::TempDir dir;
  const auto path = dir.file("c.ckpt");
  io::CheckpointData out;
  ParticleSet fluid = make_fluid(5);
  out.add_set(fluid);
  out.write(path);
  const auto in = io::CheckpointData::read(path);
  ParticleSet other("walls");
  EXPECT_THROW(in.restore_set(other), RunError);
  ParticleSet more = make_fluid(2);
  more.add_real("temperature", 1);
  EXPECT_THROW(in.restore_set(more), RunError);
  EXPECT_EQ(more.size(), 2u) << "a failed restore leaves the set alone";
}

TEST(Checkpoint, TruncatedOrForeignFileIsAnInputErrorNamingIt) {
  test::TempDir dir;
  const auto path = dir.file("full.ckpt");
  io::CheckpointData out;
  out.header.case_text = "x";
  ParticleSet fluid = make_fluid(50);
  out.add_set(fluid);
  out.blobs["b"] = "data";
  out.write(path);
  const std::string bytes = test::read_text(path);

  // Every cut (at many lengths, including inside the header, the arrays and the end mark) is rejected.
  for (std::size_t len : {std::size_t(0), std::size_t(5), std::size_t(12), std::size_t(40), bytes.size() / 2,
                          bytes.size() - 9, bytes.size() - 1}) {
    const auto cut = dir.file("cut.ckpt");
    test::write_text(cut, bytes.substr(0, len));
    try {
      io::CheckpointData::read(cut);
      FAIL() << "a file cut at " << len << " of " << bytes.size() << " bytes was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(cut), std::string::npos) << e.what();
    }
  }
  // Trailing garbage, a wrong magic, a wrong version, a huge length.
  auto expect_rejected = [&](std::string b, const char* what) {
    const auto bad = dir.file("bad.ckpt");
    test::write_text(bad, b);
    EXPECT_THROW(io::CheckpointData::read(bad), InputError) << what;
  };
  expect_rejected(bytes + "x", "trailing byte");
  std::string b = bytes;
  b[0] = 'X';
  expect_rejected(b, "magic");
  b = bytes;
  b[8] = 9;
  expect_rejected(b, "version");
  b = bytes;
  std::memset(&b[12 + 8 + 8 + 8 + 8], 0x7f, 8);  // case-text length
  expect_rejected(b, "length");
  EXPECT_THROW(io::CheckpointData::read(dir.file("absent.ckpt")), InputError);
}

TEST(Checkpoint, RewriteKeepsTheOldCheckpointUntilTheNewOneIsComplete) {
  test::TempDir dir;
  const auto path = dir.file("c.ckpt");
  io::CheckpointData first;
  first.header.step = 1;
  first.write(path);
  // The next write goes through "<path>.tmp": while it is in progress the old file is whole.
  io::CheckpointData second;
  second.header.step = 2;
  second.write(path);
  EXPECT_EQ(io::CheckpointData::read(path).header.step, 2);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
}
