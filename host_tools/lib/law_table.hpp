// law_table.hpp - a planned motion law (the planner's law.csv) as the knot
// table the controller's law player takes (firmware/include/slosh/slosh_law.h):
// knots every `seg_ticks` samples holding position, velocity and acceleration
// of the rotation centre (x, y, z) and of gamma, and the increment to the next
// knot formed in double. Written for a controller process as a small binary
// file ("SLAW", little-endian: u32 version 1, f64 dt, i32 seg_sub, i32 n_seg,
// then (n_seg + 1) x 16 f64: p[4], v[4], a[4], d[4]).
#pragma once

#include <array>
#include <ostream>
#include <string>
#include <vector>

#include "slosh/slosh_law.h"

namespace slosh {

struct LawTable {
    double dt = 1e-3;                           // sample period of the law [s]
    int seg_ticks = 10;                         // samples per segment
    std::vector<std::array<double, 16>> knots;  // p[4], v[4], a[4], d[4]
};

// Reads a law.csv (t,s,ds,dds,ddds,x,y,z,vx,vy,vz,ax,ay,az,theta,dtheta,ddtheta;
// uniform t from 0, starting and ending at rest). The end is padded at rest to
// a whole segment. Throws InputError (naming the file) on a bad or
// non-uniform table, one that does not start and end at rest, or with fewer
// than two segments.
LawTable law_table_from_csv(const std::string &path, int seg_ticks = 10);

// The same from the text of a law.csv (`path` names it in errors).
LawTable law_table_from_csv_text(const std::string &text, const std::string &path, int seg_ticks = 10);

// The knots in the player's struct (the double build's slosh_law_knot) and a
// table over them (dt, seg_sub, n_seg; `knots` must outlive it).
std::vector<slosh_law_knot> law_knots(const LawTable &t);
slosh_law law_view(const LawTable &t, const std::vector<slosh_law_knot> &knots);

void write_law_binary(std::ostream &out, const LawTable &t);

}  // namespace slosh
