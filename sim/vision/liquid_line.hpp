// liquid_line.hpp - the virtual camera: the sloshing height at the wall from
// a side view of one container (the container camera of camera.hpp).
//
// Method, per silhouette edge of the wall (left and right in the image):
//  1. Segmentation: the dyed liquid is the only blue in the view (blueness
//     b - r; the glass wall and the white background are grey), so the
//     liquid's coverage of a pixel is its blueness over that of the liquid a
//     few rows below the line in the same column (the wall's tint and the
//     lighting cancel).
//  2. Sub-pixel edge: in each column, the liquid line lies at the first fully
//     covered row minus the summed coverage of the rows above it (the
//     multisampled edge pixels carry the fraction).
//  3. Height: the ray through (column centre, edge) meets the vertical plane
//     through the container axis facing the camera; its height above the
//     rest level is the column's eta. Columns whose plane point lies between
//     band_outer and band_inner inside the wall are used.
//  4. Wall value: near a silhouette edge the liquid's outline is, for the
//     wall's first-harmonic liquid line a cos(theta) + b sin(theta) seen over
//     the chord |theta| <= acos(x/R), c0 + c1 (1 - x/R) + c2 sqrt(1 - (x/R)^2);
//     a least-squares fit over the band gives c0, the height at the wall.
// The reported eta is the larger of the two edges' heights, as the
// experiments reported the peak they saw on the wall.
#pragma once

#include <string>

#include "camera.hpp"
#include "image.hpp"

namespace slosh::sim {

struct VisionGeometry {
    double radius = 0.049;       // liquid radius R (the wall's inner radius) [m]
    double fill_height = 0.078;  // rest level above the base [m]
};

struct VisionOptions {
    double band_outer = 0.3e-3;  // columns from this far inside the wall ...
    double band_inner = 4.0e-3;  // ... to this far [m]: within it the chord's
                                 // ends stay the outline; further in, the
                                 // higher modes' bumps inside the wall take it
                                 // over and bias the fit (1.2 mm at 6 mm)
    int min_columns = 4;         // per edge
    int blue_threshold = 24;     // b - r of a pixel counted as liquid (0..255)
};

struct WallLine {
    bool ok = false;
    double eta = 0;       // height at the wall above the rest level [m]
    double theta = 0;     // wall azimuth of this edge in the container frame [rad]
    int columns = 0;      // columns fitted
    double rms_fit = 0;   // fit residual [m]
    std::string problem;  // why not ok
};

struct LiquidLine {
    WallLine left, right;
    bool ok = false;  // at least one edge measured
    double eta = 0;   // max of the measured edges [m]
};

// Throws std::invalid_argument on a bad camera, geometry, options or an image
// whose size is not the camera's.
LiquidLine measure_liquid_line(const Image &img, const CameraConfig &cam, const VisionGeometry &g,
                               const VisionOptions &opt = {});

// Wall azimuth (container frame) of the right silhouette edge of a camera's
// view; the left one is opposite.
double right_edge_azimuth(const CameraConfig &cam);

}  // namespace slosh::sim
