// motion_csv.cpp - motion CSV parser with strict checks (see header).
#include "motion_csv.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

#include "differentiate.hpp"
#include "limits.hpp"
#include "text_escape.hpp"

namespace slosh {
namespace {

std::string trim(const std::string &s)
{
    size_t a = 0, b = s.size();
    while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
    while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
    return s.substr(a, b - a);
}

std::vector<std::string> split(const std::string &line)
{
    std::vector<std::string> out;
    std::string cur;
    for (char c : line) {
        if (c == ',') {
            out.push_back(trim(cur));
            cur.clear();
        } else {
            cur += c;
        }
    }
    out.push_back(trim(cur));
    return out;
}

[[noreturn]] void fail(const std::string &name, size_t line, const std::string &what)
{
    std::ostringstream os;
    os << printable(name);
    if (line > 0) os << ":" << line;
    os << ": " << what;
    throw CsvError(os.str());
}

const std::vector<std::string> kFullTranslation = {"vx", "vy", "vz", "ax", "ay", "az"};
const std::vector<std::string> kScara = {"theta", "dtheta", "ddtheta"};
const std::vector<std::string> kTilt = {"psi", "dpsi", "ddpsi"};
const std::vector<std::string> kPose = {"qw", "qx", "qy", "qz", "wx", "wy", "wz", "dwx", "dwy", "dwz"};

}  // namespace

int CsvTable::column(const std::string &name) const
{
    for (size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return static_cast<int>(i);
    return -1;
}

NumberParse parse_double(const std::string &text, double *out)
{
    const char *s = text.c_str();
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    // The whole field must be the number: a NUL byte inside it ends the C
    // string early, so compare against the field's length, not '\0'.
    if (text.empty() || end == s || end != s + text.size()) return NumberParse::NotANumber;
    if (!std::isfinite(v)) return errno == ERANGE ? NumberParse::OutOfRange : NumberParse::NonFinite;
    // ERANGE with a finite result is an underflow: a subnormal or zero, which
    // is the correctly rounded value of the text.
    *out = v;
    return NumberParse::Ok;
}

std::string read_text_file(const std::string &path)
{
    const std::string name = printable(path);
    // O_NONBLOCK: opening a FIFO must not wait for a writer.
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) throw CsvError(name + ": cannot open for reading: " + std::strerror(errno));
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st;
    if (::fstat(fd, &st) != 0) throw CsvError(name + ": cannot stat: " + std::strerror(errno));
    if (S_ISDIR(st.st_mode)) throw CsvError(name + ": is a directory, not a file");
    if (!S_ISREG(st.st_mode)) throw CsvError(name + ": not a regular file (devices, FIFOs and sockets are not read)");
    auto too_large = [&]() {
        std::ostringstream os;
        os << name << ": file too large (more than " << kMaxInputBytes << " bytes, the limit for input files)";
        return CsvError(os.str());
    };
    if (static_cast<std::uintmax_t>(st.st_size) > kMaxInputBytes) throw too_large();
    std::string text;
    text.reserve(static_cast<size_t>(st.st_size));
    char buf[65536];
    for (;;) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw CsvError(name + ": read error: " + std::strerror(errno));
        }
        if (n == 0) break;
        // A file that grows while read (or reports no size) is bounded too.
        if (text.size() + static_cast<size_t>(n) > kMaxInputBytes) throw too_large();
        text.append(buf, static_cast<size_t>(n));
    }
    return text;
}

CsvTable parse_numeric_csv(const std::string &text, const std::string &name)
{
    CsvTable tab;
    // A UTF-8 byte-order mark (as spreadsheet programs write) before the header.
    const bool bom = text.compare(0, 3, "\xEF\xBB\xBF") == 0;
    std::istringstream in(bom ? text.substr(3) : text);
    std::string line;
    size_t lineno = 0;
    bool have_header = false;
    while (std::getline(in, line)) {
        ++lineno;
        if (trim(line).empty()) continue;
        std::vector<std::string> f = split(line);
        if (!have_header) {
            std::map<std::string, int> seen;
            for (const auto &h : f) {
                if (h.empty()) fail(name, lineno, "empty column name in header");
                if (seen[h]++) fail(name, lineno, "duplicated column '" + printable(h) + "'");
            }
            tab.header = f;
            have_header = true;
            continue;
        }
        if (f.size() != tab.header.size()) {
            std::ostringstream os;
            os << "expected " << tab.header.size() << " fields, found " << f.size();
            fail(name, lineno, os.str());
        }
        std::vector<double> row(f.size());
        for (size_t i = 0; i < f.size(); ++i) {
            double v = 0;
            const std::string col = "column '" + printable(tab.header[i]) + "': ";
            switch (parse_double(f[i], &v)) {
            case NumberParse::Ok: break;
            case NumberParse::NotANumber: fail(name, lineno, col + "not a number: '" + printable(f[i]) + "'");
            case NumberParse::NonFinite: fail(name, lineno, col + "non-finite value '" + printable(f[i]) + "'");
            case NumberParse::OutOfRange:
                fail(name, lineno, col + "out of range '" + printable(f[i]) + "' (beyond +/-1.8e308)");
            }
            row[i] = v;
        }
        tab.rows.push_back(std::move(row));
    }
    if (!have_header) fail(name, 0, "empty file (no header row)");
    return tab;
}

Motion parse_motion_csv(const std::string &text, const std::string &name, const MotionCsvOptions &opt,
                        bool *differentiated)
{
    const CsvTable tab = parse_numeric_csv(text, name);
    auto has = [&](const std::string &c) { return tab.column(c) >= 0; };
    auto count = [&](const std::vector<std::string> &cols) {
        int n = 0;
        for (const auto &c : cols) n += has(c) ? 1 : 0;
        return n;
    };
    for (const char *c : {"t", "x", "y", "z"})
        if (!has(c)) fail(name, 1, std::string("missing column '") + c + "'");

    const int n_scara = count(kScara), n_tilt = count(kTilt), n_pose = count(kPose);
    const int blocks = (n_scara > 0) + (n_tilt > 0) + (n_pose > 0);
    if (blocks == 0)
        fail(name, 1, "no rotation block: need theta,dtheta,ddtheta or psi,dpsi,ddpsi or "
                      "qw,qx,qy,qz,wx,wy,wz,dwx,dwy,dwz");
    if (blocks > 1) fail(name, 1, "more than one rotation block (theta/psi/quaternion columns mixed)");

    Motion m;
    const std::vector<std::string> *block = nullptr;
    if (n_scara) {
        m.kind = RotationKind::Scara;
        block = &kScara;
    } else if (n_tilt) {
        m.kind = RotationKind::Tilt;
        block = &kTilt;
    } else {
        m.kind = RotationKind::Pose;
        block = &kPose;
    }
    const int n_trans = count(kFullTranslation);
    const int n_block = count(*block);
    const bool position_only = (n_trans == 0) && (n_block == 1) && has((*block)[0]) && m.kind != RotationKind::Pose;
    if (!position_only) {
        for (const auto &c : kFullTranslation)
            if (!has(c)) fail(name, 1, "missing column '" + c + "' (give all of vx..az, or none with a position-only file)");
        for (const auto &c : *block)
            if (!has(c)) fail(name, 1, "missing column '" + c + "' of the " + rotation_kind_name(m.kind) + " rotation block");
    }
    const size_t min_rows = position_only ? 7 : 2;
    if (tab.rows.size() < min_rows) {
        std::ostringstream os;
        os << "need at least " << min_rows << " data rows, found " << tab.rows.size();
        fail(name, 0, os.str());
    }
    const int it = tab.column("t");
    for (size_t r = 1; r < tab.rows.size(); ++r)
        if (!(tab.rows[r][it] > tab.rows[r - 1][it])) {
            std::ostringstream os;
            os << "time not strictly increasing (t = " << tab.rows[r][it] << " after " << tab.rows[r - 1][it] << ")";
            fail(name, r + 2 /* header + 1-based */, os.str());
        }

    auto col = [&](const std::string &c, size_t r) { return tab.rows[r][tab.column(c)]; };
    m.samples.resize(tab.rows.size());
    for (size_t r = 0; r < tab.rows.size(); ++r) {
        MotionSample &s = m.samples[r];
        s.t = col("t", r);
        s.pos = {col("x", r), col("y", r), col("z", r)};
        if (position_only) {
            s.angle = col((*block)[0], r);
            continue;
        }
        s.vel = {col("vx", r), col("vy", r), col("vz", r)};
        s.acc = {col("ax", r), col("ay", r), col("az", r)};
        if (m.kind == RotationKind::Pose) {
            s.quat = {col("qw", r), col("qx", r), col("qy", r), col("qz", r)};
            const double n2 = s.quat[0] * s.quat[0] + s.quat[1] * s.quat[1] + s.quat[2] * s.quat[2] + s.quat[3] * s.quat[3];
            if (!(std::fabs(std::sqrt(n2) - 1.0) < 1e-3)) fail(name, r + 2, "quaternion is not unit length");
            s.w = {col("wx", r), col("wy", r), col("wz", r)};
            s.dw = {col("dwx", r), col("dwy", r), col("dwz", r)};
        } else {
            s.angle = col((*block)[0], r);
            s.rate = col((*block)[1], r);
            s.accel = col((*block)[2], r);
        }
    }
    if (position_only) {
        std::vector<double> t(m.samples.size()), v(m.samples.size()), d1, d2;
        for (size_t r = 0; r < t.size(); ++r) t[r] = m.samples[r].t;
        // The cubic fit visits every sample of every window: bound the window.
        const double w = opt.smooth_half_width;
        if (!(w > 0) || !std::isfinite(w)) fail(name, 0, "smoothing window (--smooth-window) must be positive and finite");
        for (size_t i = 0, lo = 0, hi = 0; i < t.size(); ++i) {
            while (t[i] - t[lo] > w) ++lo;
            if (hi < i + 1) hi = i + 1;
            while (hi < t.size() && t[hi] - t[i] <= w) ++hi;
            if (hi - lo > kMaxSmoothSamples) {
                std::ostringstream os;
                os << "smoothing window (--smooth-window) of +/-" << w << " s holds " << (hi - lo)
                   << " samples around t = " << t[i] << " s, above the limit of " << kMaxSmoothSamples
                   << " per window; give a smaller window";
                fail(name, 0, os.str());
            }
        }
        for (int axis = 0; axis < 4; ++axis) {
            for (size_t r = 0; r < t.size(); ++r) v[r] = axis < 3 ? m.samples[r].pos[axis] : m.samples[r].angle;
            differentiate(t, v, opt.smooth_half_width, &d1, &d2);
            for (size_t r = 0; r < t.size(); ++r) {
                if (axis < 3) {
                    m.samples[r].vel[axis] = d1[r];
                    m.samples[r].acc[axis] = d2[r];
                } else {
                    m.samples[r].rate = d1[r];
                    m.samples[r].accel = d2[r];
                }
            }
        }
    }
    if (differentiated) *differentiated = position_only;
    return m;
}

Motion read_motion_csv(const std::string &path, const MotionCsvOptions &opt, bool *differentiated)
{
    return parse_motion_csv(read_text_file(path), path, opt, differentiated);
}

}  // namespace slosh
