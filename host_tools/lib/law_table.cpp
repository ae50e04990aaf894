// law_table.cpp - a planner law.csv as the law player's knot table (see header).
#include "law_table.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "input_error.hpp"
#include "motion_csv.hpp"

namespace slosh {

namespace {

constexpr double kRestTol = 1e-9;  // |v|, |a| below this at the ends count as rest (the CSV's rounding)

template <class T>
void put(std::ostream &out, T v)
{
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);  // little-endian hosts only (x86-64, ARM)
    out.write(reinterpret_cast<const char *>(b), sizeof b);
}

}  // namespace

LawTable law_table_from_csv(const std::string &path, int seg_ticks)
{
    return law_table_from_csv_text(read_text_file(path), path, seg_ticks);
}

LawTable law_table_from_csv_text(const std::string &text, const std::string &path, int seg_ticks)
{
    const CsvTable t = parse_numeric_csv(text, path);
    const char *names[13] = {"t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "theta", "dtheta", "ddtheta"};
    int c[13];
    for (int i = 0; i < 13; ++i)
        if ((c[i] = t.column(names[i])) < 0) throw InputError(path + ": no column " + names[i] + " (not a law.csv of slosh plan)");
    if (t.rows.size() < 3) throw InputError(path + ": too few samples");
    if (seg_ticks < 1 || seg_ticks > 256) throw InputError("law segments must span 1..256 samples");
    LawTable L;
    L.seg_ticks = seg_ticks;
    L.dt = t.rows[1][static_cast<size_t>(c[0])] - t.rows[0][static_cast<size_t>(c[0])];
    if (!(L.dt >= 1e-4 && L.dt <= 0.01) || t.rows[0][static_cast<size_t>(c[0])] != 0.0)
        throw InputError(path + ": the law must start at t = 0 with a sample period of 0.1..10 ms");
    for (size_t k = 0; k < t.rows.size(); ++k)
        if (std::fabs(t.rows[k][static_cast<size_t>(c[0])] - static_cast<double>(k) * L.dt) > 1e-6 * L.dt + 1e-9)
            throw InputError(path + ": sample " + std::to_string(k + 1) + " is not on the uniform time grid");
    auto sample = [&](size_t k, std::array<double, 16> &kn) {
        const auto &r = t.rows[std::min(k, t.rows.size() - 1)];
        const bool padded = k >= t.rows.size();
        for (int i = 0; i < 3; ++i) {
            kn[static_cast<size_t>(i)] = r[static_cast<size_t>(c[1 + i])];
            kn[static_cast<size_t>(4 + i)] = padded ? 0.0 : r[static_cast<size_t>(c[4 + i])];
            kn[static_cast<size_t>(8 + i)] = padded ? 0.0 : r[static_cast<size_t>(c[7 + i])];
        }
        kn[3] = r[static_cast<size_t>(c[10])];
        kn[7] = padded ? 0.0 : r[static_cast<size_t>(c[11])];
        kn[11] = padded ? 0.0 : r[static_cast<size_t>(c[12])];
    };
    const size_t last = t.rows.size() - 1;
    // The padding below holds the last sample at rest: it must be at rest already.
    for (int i : {4, 5, 6, 7, 8, 9, 11, 12})
        if (std::fabs(t.rows[last][static_cast<size_t>(c[i])]) > kRestTol) throw InputError(path + ": the law does not end at rest");
    const size_t n_seg = (last + static_cast<size_t>(seg_ticks) - 1) / static_cast<size_t>(seg_ticks);
    if (n_seg < 2) throw InputError(path + ": the law is shorter than two segments");
    L.knots.resize(n_seg + 1);
    for (size_t k = 0; k <= n_seg; ++k) sample(k * static_cast<size_t>(seg_ticks), L.knots[k]);
    for (size_t e : {size_t{0}, n_seg}) {
        for (int i = 4; i < 12; ++i) {
            double &v = L.knots[e][static_cast<size_t>(i)];
            if (std::fabs(v) > kRestTol) throw InputError(path + ": the law does not " + (e ? "end" : "start") + " at rest");
            v = 0.0;
        }
    }
    for (size_t k = 0; k <= n_seg; ++k)
        for (int i = 0; i < 4; ++i)
            L.knots[k][static_cast<size_t>(12 + i)] =
                k < n_seg ? L.knots[k + 1][static_cast<size_t>(i)] - L.knots[k][static_cast<size_t>(i)] : 0.0;
    return L;
}

std::vector<slosh_law_knot> law_knots(const LawTable &t)
{
    std::vector<slosh_law_knot> knots(t.knots.size());
    for (size_t k = 0; k < knots.size(); ++k)
        for (size_t i = 0; i < 4; ++i) {
            knots[k].p[i] = t.knots[k][i];
            knots[k].v[i] = t.knots[k][4 + i];
            knots[k].a[i] = t.knots[k][8 + i];
            knots[k].d[i] = t.knots[k][12 + i];
        }
    return knots;
}

slosh_law law_view(const LawTable &t, const std::vector<slosh_law_knot> &knots)
{
    return {t.dt, static_cast<int32_t>(t.seg_ticks) << SLOSH_LAW_SUB_BITS, static_cast<int32_t>(knots.size() - 1),
            knots.data()};
}

void write_law_binary(std::ostream &out, const LawTable &t)
{
    out.write("SLAW", 4);
    put<uint32_t>(out, 1);
    put<double>(out, t.dt);
    put<int32_t>(out, static_cast<int32_t>(t.seg_ticks) << 16);
    put<int32_t>(out, static_cast<int32_t>(t.knots.size() - 1));
    for (const auto &k : t.knots)
        for (double v : k) put<double>(out, v);
}

}  // namespace slosh
