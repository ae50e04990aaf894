// motion_csv.hpp - reading and writing the motion CSV format.
//
// Header row, SI units, world frame (z up), position of the container base
// centre. Full form:
//   t,x,y,z,vx,vy,vz,ax,ay,az  plus exactly one rotation block:
//     theta,dtheta,ddtheta                       (SCARA, about the container axis)
//     psi,dpsi,ddpsi                             (tilt about the world y axis)
//     qw,qx,qy,qz,wx,wy,wz,dwx,dwy,dwz           (6-DOF, body-frame rates)
// Position-only form: t,x,y,z plus theta or psi; velocities and accelerations
// are then computed by local cubic least squares (see differentiate.hpp).
// Columns may come in any order; unknown columns are ignored. Missing or
// duplicated columns, two rotation blocks, non-numeric, non-finite or
// out-of-range values (beyond +/-1.8e308; subnormals are numbers), a NUL
// byte in a field, ragged rows and non-increasing time are errors (CsvError,
// with file:line; echoed text escaped with printable()). A UTF-8 byte-order
// mark before the header is skipped. Files are read only if they are regular
// files of at most kMaxInputBytes (limits.hpp).
#pragma once

#include "input_error.hpp"

#include <stdexcept>
#include <string>
#include <vector>

#include "motion.hpp"

namespace slosh {

struct CsvError : InputError {
    using InputError::InputError;
};

struct MotionCsvOptions {
    double smooth_half_width = 0.025;  // [s], position-only form
};

// Reads a motion file; `differentiated` tells whether derivatives were computed.
Motion read_motion_csv(const std::string &path, const MotionCsvOptions &opt = MotionCsvOptions(),
                       bool *differentiated = nullptr);
Motion parse_motion_csv(const std::string &text, const std::string &name,
                        const MotionCsvOptions &opt = MotionCsvOptions(), bool *differentiated = nullptr);

// A generic numeric CSV table (header + rows), with the same checks on values.
struct CsvTable {
    std::vector<std::string> header;
    std::vector<std::vector<double>> rows;
    int column(const std::string &name) const;  // -1 if absent
};
CsvTable parse_numeric_csv(const std::string &text, const std::string &name);
// The whole of a regular file of at most kMaxInputBytes; CsvError otherwise
// (directory, device, FIFO, socket, too large, unreadable).
std::string read_text_file(const std::string &path);

// strtod over the whole of `text` (no trailing bytes, NUL included); *out is
// set only on Ok. Subnormal results (and underflow to zero) are Ok.
enum class NumberParse { Ok, NotANumber, NonFinite, OutOfRange };
NumberParse parse_double(const std::string &text, double *out);

}  // namespace slosh
