#include "core/neighbor_list.hpp"

#include <limits>
#include <stdexcept>

namespace mpspd {

namespace {

// The two passes over one query's candidates. `Contiguous` is the case of a target
// set in cell order (grid.identity_order()): a run [b, e) of the grid is then the
// index range itself, so coordinates are read in sequence and the count loop
// vectorises; otherwise each candidate index is read from the run.
template <bool Contiguous>
struct QuerySearch {
  const CellGrid& grid;
  const double *tx, *ty, *tz;
  double radius, r2;
  const std::uint32_t* base;  // grid.sorted().data()

  // Neighbours of p, skipping target `self`.
  std::uint32_t count(double px, double py, double pz, std::uint32_t self) const {
    std::uint32_t c = 0;
    grid.for_each_candidate_run({px, py, pz}, radius, [&](const std::uint32_t* b, const std::uint32_t* e) {
      if constexpr (Contiguous) {
        const std::uint32_t j0 = std::uint32_t(b - base), j1 = std::uint32_t(e - base);
        for (std::uint32_t j = j0; j < j1; ++j) {
          const double dx = tx[j] - px, dy = ty[j] - py, dz = tz[j] - pz;
          c += std::uint32_t((dx * dx + dy * dy + dz * dz < r2) & (j != self));
        }
      } else {
        for (; b != e; ++b) {
          const std::uint32_t j = *b;
          const double dx = tx[j] - px, dy = ty[j] - py, dz = tz[j] - pz;
          c += std::uint32_t((dx * dx + dy * dy + dz * dz < r2) & (j != self));
        }
      }
    });
    return c;
  }

  // Writes the `want` neighbours of p to dst, in candidate order. Each candidate is
  // written at the next free slot and the slot kept only if it is a neighbour (no
  // branch to mispredict); the search stops when the row is full, so it never
  // writes past it. Returns how many it found (== want unless the passes disagree).
  std::uint32_t fill(double px, double py, double pz, std::uint32_t self, std::uint32_t want,
                     std::uint32_t* dst) const {
    std::uint32_t c = 0;
    grid.for_each_candidate_run({px, py, pz}, radius, [&](const std::uint32_t* b, const std::uint32_t* e) {
      const std::uint32_t n = std::uint32_t(e - b);
      const std::uint32_t j0 = std::uint32_t(b - base);
      for (std::uint32_t k = 0; k < n; ++k) {
        const std::uint32_t j = Contiguous ? j0 + k : b[k];
        const double dx = tx[j] - px, dy = ty[j] - py, dz = tz[j] - pz;
        dst[c] = j;
        c += std::uint32_t((dx * dx + dy * dy + dz * dz < r2) & (j != self));
        if (c == want) return false;
      }
      return true;
    });
    return c;
  }
};

template <bool Contiguous>
void search(const CellGrid& grid, const PointCloud& t, const PointCloud& q, std::size_t q_begin, std::size_t nq,
            double radius, bool same_set, NeighborList& out) {
  const QuerySearch<Contiguous> s{grid, t.x, t.y, t.z, radius, radius * radius, grid.sorted().data()};
  // In a same-set search query i must not list itself; otherwise no target is skipped.
  auto self_of = [&](std::size_t i) {
    return same_set ? std::uint32_t(i) : std::numeric_limits<std::uint32_t>::max();
  };
  out.start.resize(nq + 1);
  out.start[0] = 0;
  std::uint32_t* counts = out.start.data() + 1;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t k = 0; k < nq; ++k) {
    const std::size_t i = q_begin + k;
    counts[k] = s.count(q.x[i], q.y[i], q.z[i], self_of(i));
  }
  for (std::size_t k = 0; k < nq; ++k) out.start[k + 1] += out.start[k];
  out.index.resize(out.start[nq]);

  // Both passes evaluate the same expression on the same numbers; `short_rows`
  // would catch a compiler that rounded them differently (e.g. fusing a
  // multiply-add in one loop only), which would leave a row partly unfilled.
  std::size_t short_rows = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : short_rows)
  for (std::size_t k = 0; k < nq; ++k) {
    const std::uint32_t want = out.start[k + 1] - out.start[k];
    if (want == 0) continue;
    const std::size_t i = q_begin + k;
    const std::uint32_t got = s.fill(q.x[i], q.y[i], q.z[i], self_of(i), want, out.index.data() + out.start[k]);
    short_rows += (got != want);
  }
  if (short_rows)
    throw std::logic_error("find_neighbors: count and fill passes disagree (floating-point contraction?)");
}

}  // namespace

void find_neighbors(const CellGrid& grid, const PointCloud& t, const PointCloud& q, std::size_t q_begin,
                    std::size_t q_end, double radius, bool same_set, NeighborList& out) {
  if (t.n >= std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("find_neighbors: more than 2^32 - 2 target points");
  if (grid.identity_order())
    search<true>(grid, t, q, q_begin, q_end - q_begin, radius, same_set, out);
  else
    search<false>(grid, t, q, q_begin, q_end - q_begin, radius, same_set, out);
}

}  // namespace mpspd
