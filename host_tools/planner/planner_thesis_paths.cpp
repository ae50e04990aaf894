// planner_thesis_paths.cpp - the thesis' Path 2, reconstructed (see header).
#include "planner_thesis_paths.hpp"

namespace slosh {
namespace planner {

std::vector<Vec3> thesis_path2_polygon()
{
    const double z = 0.3, l = 0.2;
    return {{0, 0, 0},         {0, 0, z},         {l, 0, z},     {l, l, z},     {2 * l, l, z},
            {2 * l, 0, z},     {3 * l, 0, z},     {3 * l, l, z}, {4 * l, l, z}, {4 * l, l, 0}};
}

Path thesis_path2()
{
    const std::vector<Vec3> v = thesis_path2_polygon();
    std::vector<Vec3> c{v.front()};
    for (size_t i = 1; i + 1 < v.size(); ++i) {
        c.push_back(v[i]);
        c.push_back(v[i]);
    }
    c.push_back(v.back());
    return Path::spline(3, c);
}

WayProblem thesis_path2_volumes(double rho)
{
    const std::vector<Vec3> v = thesis_path2_polygon();
    WayProblem w;
    w.start = v.front();
    w.end = v.back();
    for (size_t i = 1; i + 1 < v.size(); ++i) {
        WayVolume s;
        s.centre = v[i];
        s.radius = rho;
        w.volumes.push_back(s);
    }
    return w;
}

}  // namespace planner
}  // namespace slosh
