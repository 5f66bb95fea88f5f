#pragma once
// Fragments of a PD body: connected components of its particles through intact
// bonds. Contact acts between fragments; within a fragment the bonds do.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mpspd::contact {

/// Bonds as compressed rows: the bonds of particle a are [offset[a], offset[a+1]), to
/// neighbor[k], intact while intact[k] != 0 (pd::BondFamily has exactly these arrays).
struct BondGraph {
  const std::uint32_t* offset = nullptr;
  const std::uint32_t* neighbor = nullptr;
  const std::uint8_t* intact = nullptr;
  std::size_t n = 0;
};

/// Labels every particle with the smallest particle index of its fragment (so the
/// labels do not depend on the thread count or the order bonds broke in) and returns
/// the number of fragments. Union-find over the intact bonds: O(bonds), serial.
std::size_t label_fragments(const BondGraph& bonds, std::int32_t* label, std::vector<std::uint32_t>& scratch);

}  // namespace mpspd::contact
