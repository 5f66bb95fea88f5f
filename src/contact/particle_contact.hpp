#pragma once
// Contact between particles of different groups: different bodies, or different
// fragments of one body (a fragment is a connected component through intact
// bonds, see fragments.hpp). Two particles touch when their centres are closer
// than the sum of their contact radii. Particles of the same group never touch
// here: their bonds hold them apart.
//
// Pairs are found with a cell grid and kept in a list with a skin, rebuilt only
// when a particle has moved more than half the skin or the groups changed, so
// the search is not repeated in every PD sub-step. Forces are gathered per
// particle (no scatter, no atomics) and the pair force is always evaluated with
// the lower index first, so the two particles of a pair receive exactly opposite
// forces and the result is the same for any thread count.
#include <cstdint>
#include <vector>

#include "contact/contact_law.hpp"
#include "contact/particles.hpp"
#include "core/cell_grid.hpp"
#include "core/neighbor_list.hpp"

namespace mpspd::contact {

class ParticleContact {
 public:
  /// skin: extra search distance as a fraction of the largest contact radius.
  explicit ParticleContact(double skin = 0.5) : skin_factor_(skin) {}

  /// Adds the contact forces between particles with different `group` to `out`.
  /// Returns the number of touching pairs.
  std::size_t add_forces(const ParticleView& p, const std::int32_t* group, const ContactLaw& law,
                         const ForceView& out);

  /// Number of pair-list rebuilds so far (for counters and tests).
  std::size_t rebuilds() const { return rebuilds_; }
  std::size_t memory_bytes() const;

 private:
  bool needs_rebuild(const ParticleView& p, const std::int32_t* group, double rmax) const;
  void rebuild(const ParticleView& p, const std::int32_t* group, double rmax);

  double skin_factor_;
  double skin_ = 0;
  std::size_t rebuilds_ = 0;
  bool single_group_ = true;
  CellGrid grid_;
  NeighborList near_, pairs_;
  std::vector<double> x0_, y0_, z0_;
  std::vector<std::int32_t> group0_;
  std::vector<std::uint32_t> touching_;
};

}  // namespace mpspd::contact
