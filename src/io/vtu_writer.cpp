#include "io/vtu_writer.hpp"

#include <fmt/format.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace mpspd::io {

namespace {

constexpr const char* kByteOrder = std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string xml_unescape(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    static const std::pair<const char*, char> entities[] = {
        {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
    bool matched = false;
    for (const auto& [text, ch] : entities) {
      const std::size_t len = std::char_traits<char>::length(text);
      if (s.compare(i, len, text) == 0) {
        out += ch;
        i += len - 1;
        matched = true;
        break;
      }
    }
    if (!matched) out += '&';
  }
  return out;
}

// One array of the appended section: its XML description and a function that
// streams its bytes. Blocks are laid out in the order they are declared.
struct Block {
  std::string xml_before_offset;  // the DataArray start tag up to ` offset="`
  std::uint64_t bytes = 0;
  std::function<void(std::ostream&)> write;
};

template <class T>
void write_raw(std::ostream& out, const T* data, std::size_t count) {
  out.write(reinterpret_cast<const char*>(data), std::streamsize(count * sizeof(T)));
}

// Interleaves the components of a vector field through a small buffer: VTK wants
// xyzxyz..., the particle set keeps x, y and z in separate arrays.
void write_interleaved(std::ostream& out, const std::vector<const double*>& comp, std::size_t n) {
  constexpr std::size_t kChunk = 4096;
  const std::size_t nc = comp.size();
  std::vector<double> buf(kChunk * nc);
  for (std::size_t b = 0; b < n; b += kChunk) {
    const std::size_t m = std::min(kChunk, n - b);
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t c = 0; c < nc; ++c) buf[i * nc + c] = comp[c][b + i];
    write_raw(out, buf.data(), m * nc);
  }
}

// Writes a sequence 0, 1, 2, ... (connectivity) or 1, 2, 3, ... (offsets) as Int64.
void write_iota(std::ostream& out, std::size_t n, std::int64_t first) {
  constexpr std::size_t kChunk = 8192;
  std::vector<std::int64_t> buf(kChunk);
  for (std::size_t b = 0; b < n; b += kChunk) {
    const std::size_t m = std::min(kChunk, n - b);
    for (std::size_t i = 0; i < m; ++i) buf[i] = first + std::int64_t(b + i);
    write_raw(out, buf.data(), m);
  }
}

std::string data_array(const char* type, const std::string& name, int ncomp) {
  std::string s = fmt::format(R"(<DataArray type="{}")", type);
  if (!name.empty()) s += fmt::format(R"( Name="{}")", xml_escape(name));
  if (ncomp != 1) s += fmt::format(R"( NumberOfComponents="{}")", ncomp);
  return s;
}

}  // namespace

void write_vtu(const std::string& path, const ParticleSet& set, double time) {
  const std::size_t n = set.owned();
  std::vector<Block> field_data, point_data, points, cells;

  field_data.push_back({data_array("Float64", "TimeValue", 1) + R"( NumberOfTuples="1")", sizeof(double),
                        [time](std::ostream& out) { write_raw(out, &time, 1); }});

  for (int f = 0; f < set.real_count(); ++f) {
    const auto& field = set.real_field(f);
    if (f == set.position_field() || !(field.flags & kFieldOutput)) continue;
    std::vector<const double*> comp;
    for (int c = 0; c < field.ncomp; ++c) comp.push_back(set.real(f, c));
    Block b{data_array("Float64", field.name, field.ncomp), std::uint64_t(n) * field.ncomp * sizeof(double), {}};
    if (field.ncomp == 1)
      b.write = [p = comp[0], n](std::ostream& out) { write_raw(out, p, n); };
    else
      b.write = [comp, n](std::ostream& out) { write_interleaved(out, comp, n); };
    point_data.push_back(std::move(b));
  }
  for (int f = 0; f < set.int_count(); ++f) {
    const auto& field = set.int_field(f);
    if (!(field.flags & kFieldOutput)) continue;
    point_data.push_back({data_array("Int32", field.name, 1), std::uint64_t(n) * sizeof(std::int32_t),
                          [p = set.integer(f), n](std::ostream& out) { write_raw(out, p, n); }});
  }

  points.push_back({data_array("Float64", "", 3), std::uint64_t(n) * 3 * sizeof(double),
                    [&set, n](std::ostream& out) { write_interleaved(out, {set.x(), set.y(), set.z()}, n); }});

  // One vertex cell per particle (VTK_VERTEX = 1), so filters that need cells work.
  cells.push_back({data_array("Int64", "connectivity", 1), std::uint64_t(n) * sizeof(std::int64_t),
                   [n](std::ostream& out) { write_iota(out, n, 0); }});
  cells.push_back({data_array("Int64", "offsets", 1), std::uint64_t(n) * sizeof(std::int64_t),
                   [n](std::ostream& out) { write_iota(out, n, 1); }});
  cells.push_back({data_array("UInt8", "types", 1), std::uint64_t(n), [n](std::ostream& out) {
                     const std::vector<std::uint8_t> ones(std::min<std::size_t>(n, 65536), 1);
                     for (std::size_t b = 0; b < n; b += ones.size())
                       write_raw(out, ones.data(), std::min(ones.size(), n - b));
                   }});

  // Each appended block is an 8-byte length (header_type UInt64) followed by the data.
  std::uint64_t offset = 0;
  std::string xml;
  auto describe = [&](const std::vector<Block>& blocks, int indent) {
    for (const auto& b : blocks) {
      xml.append(indent, ' ');
      xml += b.xml_before_offset + fmt::format(R"( format="appended" offset="{}"/>)", offset) + "\n";
      offset += sizeof(std::uint64_t) + b.bytes;
    }
  };
  xml += "<?xml version=\"1.0\"?>\n";
  xml += fmt::format(R"(<VTKFile type="UnstructuredGrid" version="1.0" byte_order="{}" header_type="UInt64">)",
                     kByteOrder);
  xml += "\n  <UnstructuredGrid>\n    <FieldData>\n";
  describe(field_data, 6);
  xml += fmt::format("    </FieldData>\n    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
  xml += "      <PointData>\n";
  describe(point_data, 8);
  xml += "      </PointData>\n      <Points>\n";
  describe(points, 8);
  xml += "      </Points>\n      <Cells>\n";
  describe(cells, 8);
  xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";

  write_file_atomic(path, [&](std::ostream& out) {
    out << xml;
    for (const auto* group : {&field_data, &point_data, &points, &cells})
      for (const auto& b : *group) {
        write_raw(out, &b.bytes, 1);
        b.write(out);
      }
    out << "\n  </AppendedData>\n</VTKFile>\n";
  });
}

void PvdSeries::add(double time, const std::string& file) {
  entries_.emplace_back(time, file);
  write();
}

void PvdSeries::truncate_after(double time) {
  std::erase_if(entries_, [time](const auto& e) { return e.first > time; });
  write();
}

void PvdSeries::load_existing() {
  entries_.clear();
  std::ifstream in(path_);
  if (!in) return;  // no series yet: the restarted run starts one
  std::string line;
  auto attribute = [](const std::string& tag, const std::string& name, std::string& value) {
    const std::string key = " " + name + "=\"";
    const std::size_t b = tag.find(key);
    if (b == std::string::npos) return false;
    const std::size_t s = b + key.size(), e = tag.find('"', s);
    if (e == std::string::npos) return false;
    value = xml_unescape(tag.substr(s, e - s));
    return true;
  };
  while (std::getline(in, line)) {
    if (line.find("<DataSet") == std::string::npos) continue;
    std::string t, file;
    if (!attribute(line, "timestep", t) || !attribute(line, "file", file))
      throw InputError(fmt::format("{}: unreadable DataSet entry '{}'", path_, line));
    char* end = nullptr;
    const double time = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0')
      throw InputError(fmt::format("{}: bad timestep '{}'", path_, t));
    entries_.emplace_back(time, file);
  }
}

void PvdSeries::write() const {
  if (path_.empty()) throw std::logic_error("PvdSeries: no path");
  std::string text = "<?xml version=\"1.0\"?>\n";
  text += fmt::format(R"(<VTKFile type="Collection" version="0.1" byte_order="{}">)", kByteOrder);
  text += "\n  <Collection>\n";
  for (const auto& [t, file] : entries_)
    text += fmt::format(R"(    <DataSet timestep="{}" group="" part="0" file="{}"/>)", t, xml_escape(file)) + "\n";
  text += "  </Collection>\n</VTKFile>\n";
  write_file_atomic(path_, [&](std::ostream& out) { out << text; });
}

}  // namespace mpspd::io
