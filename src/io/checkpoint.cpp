#include "io/checkpoint.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

// File layout (all numbers little-endian; a "string" is a u64 length then its bytes):
//   "MPSPDCK1"  u32 version
//   header:  f64 time, i64 step, f64 next_output_time, i64 output_index, string case_text
//   u64 set count, per set:
//     string name, u64 n, i32 next_id,
//     u32 real-field count, per field: string name, u32 ncomp, ncomp arrays of n f64
//     u32 int-field count,  per field: string name, n i32
//   u64 blob count, per blob: string name, string data
//   "MPSPDEND"
// Every length is checked against the bytes left in the file before anything is
// allocated, so a corrupt or truncated file is reported, never half-read.

namespace mpspd::io {

namespace {

constexpr char kMagic[8] = {'M', 'P', 'S', 'P', 'D', 'C', 'K', '1'};
constexpr char kEndMark[8] = {'M', 'P', 'S', 'P', 'D', 'E', 'N', 'D'};
constexpr std::uint32_t kVersion = 1;
constexpr bool kLittle = std::endian::native == std::endian::little;

template <class T>
T byteswapped(T v) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  std::reverse(b, b + sizeof(T));
  std::memcpy(&v, b, sizeof(T));
  return v;
}

class Writer {
 public:
  explicit Writer(std::ostream& out) : out_(out) {}
  template <class T>
  void value(T v) {
    if constexpr (!kLittle) v = byteswapped(v);
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void array(const T* p, std::size_t n) {
    if constexpr (kLittle) {
      out_.write(reinterpret_cast<const char*>(p), std::streamsize(n * sizeof(T)));
    } else {
      for (std::size_t i = 0; i < n; ++i) value(p[i]);
    }
  }
  void string(const std::string& s) {
    value<std::uint64_t>(s.size());
    out_.write(s.data(), std::streamsize(s.size()));
  }
  void bytes(const char* p, std::size_t n) { out_.write(p, std::streamsize(n)); }

 private:
  std::ostream& out_;
};

class Reader {
 public:
  Reader(std::istream& in, std::uint64_t size, const std::string& path) : in_(in), left_(size), path_(path) {}

  [[noreturn]] void corrupt(const std::string& what) const {
    throw InputError(fmt::format("checkpoint '{}' is corrupt or truncated: {}", path_, what));
  }
  void need(std::uint64_t n, const char* what) {
    if (n > left_) corrupt(fmt::format("{} needs {} bytes, {} left", what, n, left_));
  }
  void bytes(char* p, std::uint64_t n, const char* what) {
    need(n, what);
    in_.read(p, std::streamsize(n));
    if (!in_) corrupt(fmt::format("read error in {}", what));
    left_ -= n;
  }
  template <class T>
  T value(const char* what) {
    T v;
    bytes(reinterpret_cast<char*>(&v), sizeof(T), what);
    if constexpr (!kLittle) v = byteswapped(v);
    return v;
  }
  template <class T>
  void array(std::vector<T>& out, std::uint64_t n, const char* what) {
    if (n > left_ / sizeof(T)) corrupt(fmt::format("{} of {} values does not fit in the file", what, n));
    out.resize(n);
    bytes(reinterpret_cast<char*>(out.data()), n * sizeof(T), what);
    if constexpr (!kLittle)
      for (auto& v : out) v = byteswapped(v);
  }
  std::string string(const char* what) {
    const auto n = value<std::uint64_t>(what);
    need(n, what);
    std::string s(n, '\0');
    bytes(s.data(), n, what);
    return s;
  }
  std::uint64_t left() const { return left_; }

 private:
  std::istream& in_;
  std::uint64_t left_;
  const std::string& path_;
};

}  // namespace

void CheckpointData::add_set(const ParticleSet& set) {
  if (sets_.count(set.name())) throw std::logic_error("checkpoint: two particle sets named '" + set.name() + "'");
  SavedSet& s = sets_[set.name()];
  s.n = set.size();
  s.next_id = set.next_id();
  for (int f = 0; f < set.real_count(); ++f) {
    const auto& field = set.real_field(f);
    if (field.flags & kFieldCheckpoint) s.reals[field.name] = field.comp;
  }
  for (int f = 0; f < set.int_count(); ++f) {
    const auto& field = set.int_field(f);
    if (field.flags & kFieldCheckpoint) s.ints[field.name] = field.data;
  }
}

void CheckpointData::restore_set(ParticleSet& set) const {
  const auto it = sets_.find(set.name());
  if (it == sets_.end()) throw RunError("checkpoint has no particle set '" + set.name() + "'");
  const SavedSet& s = it->second;
  // Check everything before touching the set, so a mismatch leaves it as it was.
  for (int f = 0; f < set.real_count(); ++f) {
    const auto& field = set.real_field(f);
    if (!(field.flags & kFieldCheckpoint)) continue;
    const auto r = s.reals.find(field.name);
    if (r == s.reals.end())
      throw RunError(fmt::format("checkpoint set '{}' lacks field '{}'", set.name(), field.name));
    if (r->second.size() != std::size_t(field.ncomp))
      throw RunError(fmt::format("checkpoint set '{}' field '{}' has {} components, the run has {}", set.name(),
                                 field.name, r->second.size(), field.ncomp));
  }
  for (int f = 0; f < set.int_count(); ++f) {
    const auto& field = set.int_field(f);
    if ((field.flags & kFieldCheckpoint) && !s.ints.count(field.name))
      throw RunError(fmt::format("checkpoint set '{}' lacks field '{}'", set.name(), field.name));
  }
  set.resize(s.n);
  for (int f = 0; f < set.real_count(); ++f) {
    auto& field = set.real_field(f);
    if (!(field.flags & kFieldCheckpoint)) continue;
    const auto& saved = s.reals.at(field.name);
    for (int c = 0; c < field.ncomp; ++c) std::copy(saved[c].begin(), saved[c].end(), field.comp[c].begin());
  }
  for (int f = 0; f < set.int_count(); ++f) {
    auto& field = set.int_field(f);
    if (field.flags & kFieldCheckpoint) {
      const auto& saved = s.ints.at(field.name);
      std::copy(saved.begin(), saved.end(), field.data.begin());
    }
  }
  set.set_next_id(s.next_id);
}

void CheckpointData::write(const std::string& path) const {
  write_file_atomic(path, [&](std::ostream& out) {
    Writer w(out);
    w.bytes(kMagic, sizeof kMagic);
    w.value(kVersion);
    w.value(header.time);
    w.value(header.step);
    w.value(header.next_output_time);
    w.value(header.output_index);
    w.string(header.case_text);
    w.value<std::uint64_t>(sets_.size());
    for (const auto& [name, s] : sets_) {
      w.string(name);
      w.value(s.n);
      w.value(s.next_id);
      w.value<std::uint32_t>(std::uint32_t(s.reals.size()));
      for (const auto& [fname, comps] : s.reals) {
        w.string(fname);
        w.value<std::uint32_t>(std::uint32_t(comps.size()));
        for (const auto& c : comps) w.array(c.data(), c.size());
      }
      w.value<std::uint32_t>(std::uint32_t(s.ints.size()));
      for (const auto& [fname, data] : s.ints) {
        w.string(fname);
        w.array(data.data(), data.size());
      }
    }
    w.value<std::uint64_t>(blobs.size());
    for (const auto& [name, data] : blobs) {
      w.string(name);
      w.string(data);
    }
    w.bytes(kEndMark, sizeof kEndMark);
  });
}

CheckpointData CheckpointData::read(const std::string& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(fmt::format("cannot read checkpoint '{}': {}", path, ec.message()));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("cannot open checkpoint '{}'", path));
  Reader r(in, size, path);

  char magic[8];
  if (size < sizeof magic) r.corrupt("file too short to be a checkpoint");
  r.bytes(magic, sizeof magic, "magic");
  if (std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw InputError(fmt::format("'{}' is not an mpspd checkpoint (bad magic)", path));
  const auto version = r.value<std::uint32_t>("version");
  if (version != kVersion)
    throw InputError(fmt::format("checkpoint '{}' has format version {}, this build reads {}", path, version, kVersion));

  CheckpointData d;
  d.header.time = r.value<double>("time");
  d.header.step = r.value<std::int64_t>("step");
  d.header.next_output_time = r.value<double>("next_output_time");
  d.header.output_index = r.value<std::int64_t>("output_index");
  d.header.case_text = r.string("case text");

  const auto nsets = r.value<std::uint64_t>("set count");
  for (std::uint64_t k = 0; k < nsets; ++k) {
    const std::string name = r.string("set name");
    SavedSet& s = d.sets_[name];
    s.n = r.value<std::uint64_t>("particle count");
    s.next_id = r.value<std::int32_t>("next id");
    const auto nreal = r.value<std::uint32_t>("real-field count");
    for (std::uint32_t f = 0; f < nreal; ++f) {
      const std::string fname = r.string("field name");
      const auto ncomp = r.value<std::uint32_t>("component count");
      if (ncomp == 0 || ncomp > 64) r.corrupt(fmt::format("field '{}' of set '{}' has {} components", fname, name, ncomp));
      auto& comps = s.reals[fname];
      comps.resize(ncomp);
      for (auto& c : comps) r.array(c, s.n, "real field");
    }
    const auto nint = r.value<std::uint32_t>("int-field count");
    for (std::uint32_t f = 0; f < nint; ++f) {
      const std::string fname = r.string("field name");
      r.array(s.ints[fname], s.n, "int field");
    }
  }
  const auto nblobs = r.value<std::uint64_t>("blob count");
  for (std::uint64_t k = 0; k < nblobs; ++k) {
    const std::string name = r.string("blob name");
    d.blobs[name] = r.string("blob");
  }
  char end[8];
  r.bytes(end, sizeof end, "end mark");
  if (std::memcmp(end, kEndMark, sizeof end) != 0) r.corrupt("end mark missing");
  if (r.left() != 0) r.corrupt(fmt::format("{} unexpected bytes after the end mark", r.left()));
  return d;
}

}  // namespace mpspd::io
