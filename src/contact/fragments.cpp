#include "contact/fragments.hpp"

namespace mpspd::contact {

std::size_t label_fragments(const BondGraph& g, std::int32_t* label, std::vector<std::uint32_t>& parent) {
  const std::size_t n = g.n;
  parent.resize(n);
  for (std::size_t a = 0; a < n; ++a) parent[a] = std::uint32_t(a);
  auto find = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];  // path halving
    return a;
  };
  for (std::size_t a = 0; a < n; ++a)
    for (std::uint32_t k = g.offset[a]; k < g.offset[a + 1]; ++k) {
      if (!g.intact[k]) continue;
      const std::uint32_t ra = find(std::uint32_t(a)), rb = find(g.neighbor[k]);
      // The smaller index becomes the root, so each root is its component's smallest index.
      if (ra < rb) parent[rb] = ra;
      else if (rb < ra) parent[ra] = rb;
    }
  std::size_t fragments = 0;
  for (std::size_t a = 0; a < n; ++a) {
    const std::uint32_t r = find(std::uint32_t(a));
    label[a] = std::int32_t(r);
    fragments += (r == a);
  }
  return fragments;
}

}  // namespace mpspd::contact
