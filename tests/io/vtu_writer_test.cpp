#include "io/vtu_writer.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <regex>

#include "temp_dir.hpp"

using namespace mpspd;

namespace {

// The parts of a VTU file this writer produces: each DataArray's attributes and the
// raw bytes of its appended block (after the UInt64 length).
struct ParsedVtu {
  std::string xml;
  std::map<std::string, std::map<std::string, std::string>> arrays;  // by Name ("" = points)
  std::map<std::string, std::string> data;
  std::size_t appended_end = 0;
};

ParsedVtu parse(const std::string& bytes) {
  ParsedVtu v;
  const std::size_t mark = bytes.find("<AppendedData encoding=\"raw\">");
  EXPECT_NE(mark, std::string::npos);
  const std::size_t base = bytes.find('_', mark) + 1;
  v.xml = bytes.substr(0, base);
  const std::regex tag(R"(<DataArray([^>]*)/>)"), attr(R"((\w+)="([^"]*)\")");
  for (auto it = std::sregex_iterator(v.xml.begin(), v.xml.end(), tag); it != std::sregex_iterator(); ++it) {
    std::map<std::string, std::string> a;
    const std::string body = (*it)[1];
    for (auto at = std::sregex_iterator(body.begin(), body.end(), attr); at != std::sregex_iterator(); ++at)
      a[(*at)[1]] = (*at)[2];
    const std::size_t off = base + std::stoull(a["offset"]);
    std::uint64_t len = 0;
    std::memcpy(&len, bytes.data() + off, 8);
    EXPECT_LE(off + 8 + len, bytes.size());
    v.data[a["Name"]] = bytes.substr(off + 8, len);
    v.appended_end = std::max(v.appended_end, off + 8 + len);
    v.arrays[a["Name"]] = a;
  }
  return v;
}

template <class T>
std::vector<T> as(const std::string& raw) {
  std::vector<T> v(raw.size() / sizeof(T));
  std::memcpy(v.data(), raw.data(), v.size() * sizeof(T));
  return v;
}

}  // namespace

TEST(VtuWriter, HeaderSizesAndValues) {
  test::TempDir dir;
  ParticleSet s("fluid");
  const int vel = s.add_real("velocity", 3);
  const int p = s.add_real("pressure", 1);
  s.add_real("hidden", 1, kFieldCheckpoint);
  const int type = s.add_int("type");
  s.resize(5);
  for (std::size_t i = 0; i < 5; ++i) {
    s.set_position(i, {double(i), 10.0 + i, 20.0 + i});
    for (int c = 0; c < 3; ++c) s.real(vel, c)[i] = 100.0 * c + i;
    s.real(p)[i] = -0.5 * i;
    s.integer(type)[i] = int(i) * 7;
  }
  const auto path = dir.file("fluid_0000.vtu");
  io::write_vtu(path, s, 1.25);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const std::string bytes = test::read_text(path);
  const ParsedVtu v = parse(bytes);

  EXPECT_NE(v.xml.find(R"(type="UnstructuredGrid")"), std::string::npos);
  EXPECT_NE(v.xml.find(R"(header_type="UInt64")"), std::string::npos);
  EXPECT_NE(v.xml.find(R"(byte_order="LittleEndian")"), std::string::npos);
  EXPECT_NE(v.xml.find(R"(NumberOfPoints="5" NumberOfCells="5")"), std::string::npos);
  EXPECT_EQ(v.arrays.count("hidden"), 0u) << "checkpoint-only fields stay out of the VTU";
  EXPECT_EQ(v.arrays.count("position"), 0u) << "positions are the points, not a field";
  // The file ends right after the last block: nothing lost, nothing extra.
  EXPECT_EQ(bytes.substr(v.appended_end), "\n  </AppendedData>\n</VTKFile>\n");

  EXPECT_EQ(v.arrays.at("velocity").at("NumberOfComponents"), "3");
  EXPECT_EQ(v.arrays.at("velocity").at("type"), "Float64");
  EXPECT_EQ(v.arrays.at("id").at("type"), "Int32");
  EXPECT_EQ(v.arrays.at("types").at("type"), "UInt8");
  EXPECT_EQ(as<double>(v.data.at("TimeValue")), std::vector<double>{1.25});
  EXPECT_EQ(as<double>(v.data.at("pressure")), (std::vector<double>{0, -0.5, -1, -1.5, -2}));
  EXPECT_EQ(as<std::int32_t>(v.data.at("type")), (std::vector<std::int32_t>{0, 7, 14, 21, 28}));
  EXPECT_EQ(as<std::int32_t>(v.data.at("id")), (std::vector<std::int32_t>{0, 1, 2, 3, 4}));
  const auto vv = as<double>(v.data.at("velocity"));
  ASSERT_EQ(vv.size(), 15u);
  for (std::size_t i = 0; i < 5; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(vv[3 * i + c], 100.0 * c + i) << "interleaved xyz";
  const auto pts = as<double>(v.data.at(""));
  ASSERT_EQ(pts.size(), 15u);
  EXPECT_EQ(pts[3 * 4 + 0], 4.0);
  EXPECT_EQ(pts[3 * 4 + 1], 14.0);
  EXPECT_EQ(pts[3 * 4 + 2], 24.0);
  EXPECT_EQ(as<std::int64_t>(v.data.at("connectivity")), (std::vector<std::int64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(as<std::int64_t>(v.data.at("offsets")), (std::vector<std::int64_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(v.data.at("types"), std::string(5, '\x01'));
}

TEST(VtuWriter, OnlyOwnedParticlesAndEmptySets) {
  test::TempDir dir;
  ParticleSet empty("walls");
  io::write_vtu(dir.file("e.vtu"), empty, 0);
  const ParsedVtu e = parse(test::read_text(dir.file("e.vtu")));
  EXPECT_NE(e.xml.find(R"(NumberOfPoints="0")"), std::string::npos);
  EXPECT_TRUE(e.data.at("").empty());

  // 20 000 particles: more than one chunk of the interleaving buffer.
  ParticleSet big("big");
  big.resize(20000);
  for (std::size_t i = 0; i < big.size(); ++i) big.set_position(i, {double(i), -double(i), 0.5});
  io::write_vtu(dir.file("b.vtu"), big, 0);
  const auto pts = as<double>(parse(test::read_text(dir.file("b.vtu"))).data.at(""));
  ASSERT_EQ(pts.size(), 60000u);
  for (std::size_t i = 0; i < big.size(); i += 997) EXPECT_EQ(pts[3 * i + 1], -double(i));
}

TEST(PvdSeries, AddTruncateAndReload) {
  test::TempDir dir;
  const auto path = dir.file("fluid.pvd");
  io::PvdSeries pvd(path);
  pvd.add(0.0, "fluid/fluid_0000.vtu");
  pvd.add(0.1, "fluid/fluid_0001.vtu");
  pvd.add(1.0 / 3.0, "fluid/a&b_0002.vtu");
  const std::string text = test::read_text(path);
  EXPECT_NE(text.find(R"(type="Collection")"), std::string::npos);
  EXPECT_NE(text.find(R"(timestep="0.1" group="" part="0" file="fluid/fluid_0001.vtu")"), std::string::npos);
  EXPECT_NE(text.find("a&amp;b"), std::string::npos);

  io::PvdSeries again(path);
  again.load_existing();
  ASSERT_EQ(again.size(), 3u);
  again.truncate_after(0.1);
  EXPECT_EQ(again.size(), 2u);
  again.add(0.2, "fluid/fluid_0002.vtu");

  io::PvdSeries third(path);
  third.load_existing();
  EXPECT_EQ(third.size(), 3u);
  const std::string t3 = test::read_text(path);
  EXPECT_EQ(t3.find("a&amp;b"), std::string::npos);
  EXPECT_NE(t3.find(R"(timestep="0.2")"), std::string::npos);

  io::PvdSeries none(dir.file("absent.pvd"));
  none.load_existing();
  EXPECT_EQ(none.size(), 0u);
}
