// planner_thesis_paths.hpp - the thesis' Path 2 (Fig. 3.11; Trajectory 2 with
// theta 0 -> pi, section 3.4), reconstructed. The thesis gives Path 2 only as
// a figure, without coordinates; what the text says of it: "sharp turns,
// almost at right angles" (section 5.3.3), 8 waypoints on it (Fig. 4.3) and 8
// way-volumes of rho = 50 mm (Fig. 4.13). The reconstruction (not the thesis'
// geometry, so its figures are a comparison of problems of the same kind, not
// of the same problem): from O up 0.3 m, a meander of seven 0.2 m legs in the
// horizontal plane at z = 0.3 m turning through 90 degrees at each corner
// (+x, +y, +x, -y, +x, +y, +x), then down 0.3 m; 8 right-angle corners in all.
// As a path: the clamped uniform cubic B-spline whose control polygon is the
// start, every corner twice and the end (18 control points): it turns tightly
// near each corner (a doubled control point pulls the curve to within a few
// centimetres of it) without stopping, |dr/ds| > 0 everywhere.
#pragma once

#include <vector>

#include "planner_path.hpp"
#include "planner_volumes.hpp"

namespace slosh {
namespace planner {

// Start, the 8 corners, end [m].
std::vector<Vec3> thesis_path2_polygon();
Path thesis_path2();
// The way-volume problem on it (thesis Fig. 4.13): spheres of radius rho at
// the 8 corners, start and end as the path's.
WayProblem thesis_path2_volumes(double rho = 0.05);

}  // namespace planner
}  // namespace slosh
