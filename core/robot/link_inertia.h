#pragma once
// Mass and inertia of a link from its geometry, for URDFs whose moving links have no
// <inertial> (as MuJoCo's inertiafromgeom does): uniform density over the shapes' volume.
#include <string>
#include <vector>

#include "core/common/diagnostic.h"
#include "core/robot/robot_model.h"

namespace scs {

// MuJoCo's default density (water), so a description that works there weighs the same
// here. Real links are mostly hollow aluminium, so the result is an order of magnitude,
// not a measurement; the loader says so in its warning.
constexpr double kLinkDensity_kg_m3 = 1000.0;

// Mass properties of `shapes` (each placed at its X_LG in the link frame L) filled with
// `density`: boxes, cylinders and spheres exactly; a mesh as the convex hull of its
// vertices (what the simulation collides with), or its bounding box if the hull is flat.
// Shapes whose mesh cannot be read add nothing. The result's frame C has the link's axes,
// its origin at the centre of mass. An error if no shape has a positive volume.
[[nodiscard]] Expected<Inertial> inertial_from_shapes(const std::vector<Geometry>& shapes,
                                                      double density_kg_m3 = kLinkDensity_kg_m3);

// "box", "cylinder", "sphere" or "mesh".
[[nodiscard]] const char* to_string(Geometry::Type type);

}  // namespace scs
