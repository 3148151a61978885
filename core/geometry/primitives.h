#pragma once
// Unit primitives as triangle meshes, scaled per draw: URDF boxes, cylinders and
// spheres, scene parts, axes, contact markers.
#include "core/geometry/mesh_asset.h"

namespace scs {

// Axis-aligned cube of edge 1 centred at the origin, flat normals.
[[nodiscard]] SubMesh make_unit_box();
// Radius 1, length 1 along z, centred at the origin (URDF cylinder convention);
// smooth sides, flat caps.
[[nodiscard]] SubMesh make_unit_cylinder(int segments = 32);
// Radius 1 at the origin.
[[nodiscard]] SubMesh make_unit_sphere(int segments = 24, int rings = 16);
// The square [-1, 1]^2 in the xy-plane, normal +z (ground grid).
[[nodiscard]] SubMesh make_unit_quad();

}  // namespace scs
