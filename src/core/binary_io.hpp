#pragma once
// Raw binary read/write of trivially copyable values, for module state in checkpoints
// (Module::save_state / load_state). One place, so every module reports a truncated
// checkpoint the same way.
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/error.hpp"

namespace mpspd {

template <class T>
void put_raw(std::ostream& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}

/// Reads one value; `who` names the module in the error of a truncated checkpoint.
template <class T>
void take_raw(std::istream& in, T& v, std::string_view who) {
  static_assert(std::is_trivially_copyable_v<T>);
  in.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!in) throw RunError(std::string(who) + ": checkpoint state is truncated");
}

/// A vector as its length and then its elements.
template <class T>
void put_vector(std::ostream& out, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put_raw(out, std::uint64_t(v.size()));
  out.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}

/// Reads a vector of put_vector; a length beyond `max_size` is reported as a damaged checkpoint.
template <class T>
void take_vector(std::istream& in, std::vector<T>& v, std::string_view who, std::uint64_t max_size = 1ull << 32) {
  std::uint64_t n = 0;
  take_raw(in, n, who);
  if (n > max_size) throw RunError(std::string(who) + ": checkpoint state is damaged (a vector of " +
                                   std::to_string(n) + " elements)");
  v.resize(std::size_t(n));
  in.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T)));
  if (!in) throw RunError(std::string(who) + ": checkpoint state is truncated");
}

}  // namespace mpspd
