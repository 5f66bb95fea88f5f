#pragma once
// Sums over particles that give the same bits for any thread count: fixed chunks
// summed in parallel, then the chunk totals summed in order. Energies and
// contact forces go through here so that restarts and thread counts agree.
#include <cstddef>
#include <vector>

#include "core/vec3.hpp"

namespace mpspd::pd {

constexpr std::size_t kReduceChunk = 2048;

/// Sum of f(i) for i in [0, n). `scratch` is reused between calls (no allocation once grown).
template <class F>
double ordered_sum(std::size_t n, std::vector<double>& scratch, F&& f) {
  const std::size_t chunks = (n + kReduceChunk - 1) / kReduceChunk;
  if (scratch.size() < chunks) scratch.resize(chunks);
  double* part = scratch.data();
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    double s = 0;
    const std::size_t e = (c + 1) * kReduceChunk < n ? (c + 1) * kReduceChunk : n;
    for (std::size_t i = c * kReduceChunk; i < e; ++i) s += f(i);
    part[c] = s;
  }
  double total = 0;
  for (std::size_t c = 0; c < chunks; ++c) total += part[c];
  return total;
}

template <class F>
Vec3 ordered_sum_vec(std::size_t n, std::vector<Vec3>& scratch, F&& f) {
  const std::size_t chunks = (n + kReduceChunk - 1) / kReduceChunk;
  if (scratch.size() < chunks) scratch.resize(chunks);
  Vec3* part = scratch.data();
#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < chunks; ++c) {
    Vec3 s;
    const std::size_t e = (c + 1) * kReduceChunk < n ? (c + 1) * kReduceChunk : n;
    for (std::size_t i = c * kReduceChunk; i < e; ++i) s += f(i);
    part[c] = s;
  }
  Vec3 total;
  for (std::size_t c = 0; c < chunks; ++c) total += part[c];
  return total;
}

}  // namespace mpspd::pd
