#pragma once
// Sums over particles that give the same bits for any thread count: fixed chunks
// summed in parallel, then the chunk totals summed in order. Energies, total
// forces and contact forces go through here so that restarts and thread counts agree.
#include <cstddef>
#include <vector>

namespace mpspd {

constexpr std::size_t kReduceChunk = 2048;

/// Sum of f(i) for i in [0, n), for any T with T{} as zero and +=  (double, Vec3).
/// `scratch` holds the chunk totals and is reused between calls (no allocation once grown).
template <class T, class F>
T ordered_sum(std::size_t n, std::vector<T>& scratch, F&& f) {
  const std::size_t chunks = (n + kReduceChunk - 1) / kReduceChunk;
  if (scratch.size() < chunks) scratch.resize(chunks);
  T* part = scratch.data();
#pragma omp parallel for schedule(static) if (chunks > 1)
  for (std::size_t c = 0; c < chunks; ++c) {
    T s{};
    const std::size_t e = (c + 1) * kReduceChunk < n ? (c + 1) * kReduceChunk : n;
    for (std::size_t i = c * kReduceChunk; i < e; ++i) s += f(i);
    part[c] = s;
  }
  T total{};
  for (std::size_t c = 0; c < chunks; ++c) total += part[c];
  return total;
}

}  // namespace mpspd
