#pragma once
// A pre-crack: a flat rectangle through the material that no bond may cross.
#include "core/vec3.hpp"

namespace mpspd {
class ConfigNode;
}

namespace mpspd::geometry {

struct CrackSurface {
  Vec3 corner;   // one corner of the rectangle
  Vec3 edge_u;   // first edge (vector from corner)
  Vec3 edge_v;   // second edge (vector from corner)
  /// True if the segment a-b passes through the rectangle.
  bool crosses(const Vec3& a, const Vec3& b) const;
};

/// Reads `{corner: [x,y,z], edge_u: [..], edge_v: [..]}`.
CrackSurface parse_crack(const ConfigNode& node);

}  // namespace mpspd::geometry
