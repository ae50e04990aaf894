// cli_args.cpp - option parsing (see header).
#include "cli_args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "motion_csv.hpp"
#include "text_escape.hpp"

namespace slosh {

Args::Args(const std::vector<std::string> &argv, const std::set<std::string> &valued,
           const std::set<std::string> &flags)
{
    for (size_t i = 0; i < argv.size(); ++i) {
        const std::string &a = argv[i];
        if (a.size() < 3 || a.compare(0, 2, "--") != 0) throw UsageError("unexpected argument '" + printable(a) + "'");
        std::string name = a.substr(2), value;
        const size_t eq = name.find('=');
        bool inline_value = false;
        if (eq != std::string::npos) {
            value = name.substr(eq + 1);
            name = name.substr(0, eq);
            inline_value = true;
        }
        if (values_.count(name) || flags_.count(name)) throw UsageError("option --" + printable(name) + " given twice");
        if (valued.count(name)) {
            if (!inline_value) {
                if (i + 1 >= argv.size()) throw UsageError("option --" + name + " needs a value");
                value = argv[++i];
            }
            values_[name] = value;
        } else if (flags.count(name)) {
            if (inline_value) throw UsageError("option --" + printable(name) + " takes no value");
            flags_.insert(name);
        } else {
            throw UsageError("unknown option --" + printable(name) + " (see --help)");
        }
    }
}

std::string Args::str(const std::string &name, const std::string &def) const
{
    auto it = values_.find(name);
    return it == values_.end() ? def : it->second;
}

std::optional<std::string> Args::opt(const std::string &name) const
{
    auto it = values_.find(name);
    if (it == values_.end()) return std::nullopt;
    return it->second;
}

std::string Args::required(const std::string &name) const
{
    auto it = values_.find(name);
    if (it == values_.end() || it->second.empty()) throw UsageError("missing required option --" + name);
    return it->second;
}

double parse_number(const std::string &name, const std::string &text)
{
    double v = 0;
    switch (parse_double(text, &v)) {
    case NumberParse::Ok: return v;
    case NumberParse::NotANumber: throw UsageError("--" + name + ": not a number: '" + printable(text) + "'");
    case NumberParse::NonFinite: throw UsageError("--" + name + ": must be finite, got '" + printable(text) + "'");
    case NumberParse::OutOfRange:
        throw UsageError("--" + name + ": out of range (beyond +/-1.8e308): '" + printable(text) + "'");
    }
    return v;
}

std::vector<double> parse_number_list(const std::string &name, const std::string &text, size_t count,
                                      const char *shape)
{
    std::vector<double> out;
    size_t start = 0;
    for (;;) {
        const size_t comma = text.find(',', start);
        const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        if (item.empty())
            throw UsageError("--" + name + ": empty element in '" + printable(text) + "' (expected " + shape + ")");
        out.push_back(parse_number(name, item));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    if (out.size() != count) {
        std::ostringstream os;
        os << "--" << name << ": expected " << shape << " (" << count << " numbers), got " << out.size() << " in '"
           << printable(text) << "'";
        throw UsageError(os.str());
    }
    return out;
}

double Args::number(const std::string &name, double def, bool positive) const
{
    auto o = opt(name);
    if (!o) return def;
    const double v = parse_number(name, *o);
    if (positive && !(v > 0)) throw UsageError("--" + name + ": must be positive, got " + printable(*o));
    return v;
}

int Args::integer(const std::string &name, int def, int lo, int hi) const
{
    auto o = opt(name);
    if (!o) return def;
    const char *s = o->c_str();
    char *end = nullptr;
    errno = 0;
    const long v = std::strtol(s, &end, 10);
    if (o->empty() || end == s || end != s + o->size() || errno == ERANGE)
        throw UsageError("--" + name + ": not an integer: '" + printable(*o) + "'");
    if (v < lo || v > hi) {
        std::ostringstream os;
        os << "--" << name << ": must be in " << lo << ".." << hi << ", got " << v;
        throw UsageError(os.str());
    }
    return static_cast<int>(v);
}

namespace {
const std::pair<const char *, slosh_model_kind> kModels[] = {
    {"pmd", SLOSH_MODEL_PMD}, {"pmsd", SLOSH_MODEL_PMSD}, {"lmsd", SLOSH_MODEL_LMSD}, {"pen", SLOSH_MODEL_PEN}};
const std::pair<const char *, slosh_height_formula> kFormulas[] = {
    {"pmsd", SLOSH_HEIGHT_PMSD},         {"pen-tan", SLOSH_HEIGHT_PEN_TAN}, {"pen-tan-xy", SLOSH_HEIGHT_PEN_TAN_XY},
    {"pen-rad", SLOSH_HEIGHT_PEN_RAD},   {"pen-vert", SLOSH_HEIGHT_PEN_VERT}, {"l", SLOSH_HEIGHT_L},
    {"nl", SLOSH_HEIGHT_NL},             {"lp", SLOSH_HEIGHT_LP}};
}  // namespace

slosh_model_kind parse_model(const std::string &s)
{
    for (const auto &m : kModels)
        if (s == m.first) return m.second;
    throw UsageError("--model: unknown model '" + printable(s) + "' (pmd, pmsd, lmsd, pen)");
}

slosh_height_formula parse_height_formula(const std::string &s)
{
    for (const auto &f : kFormulas)
        if (s == f.first) return f.second;
    throw UsageError("--height-formula: unknown formula '" + printable(s) + "' (pmsd, pen-tan, pen-tan-xy, pen-rad, pen-vert, l, nl, lp)");
}

const char *model_name(slosh_model_kind k)
{
    for (const auto &m : kModels)
        if (k == m.second) return m.first;
    return "?";
}

const char *height_formula_name(slosh_height_formula f)
{
    for (const auto &x : kFormulas)
        if (f == x.second) return x.first;
    return "?";
}

const std::set<std::string> kModelOptions = {"model", "height-formula", "modes", "alpha", "w"};
const std::set<std::string> kContainerOptions = {"radius", "height", "density", "viscosity", "gravity"};

ModelChoice model_from_args(const Args &a)
{
    ModelChoice c;
    slosh_estimator_config &cfg = c.settings.config;
    cfg.model = parse_model(a.str("model", "pmd"));
    const bool pen = cfg.model == SLOSH_MODEL_PEN;
    cfg.formula = parse_height_formula(a.str("height-formula", pen ? "pen-tan" : "pmsd"));
    if (slosh_height_check(cfg.model, cfg.formula) != SLOSH_OK)
        throw UsageError(std::string("--height-formula ") + height_formula_name(cfg.formula) +
                         " is not defined for --model " + model_name(cfg.model) +
                         (pen ? " (use pen-tan, pen-tan-xy, pen-rad or pen-vert)" : " (use pmsd, l, nl or lp)"));
    c.n_modes = a.integer("modes", 3, 1, SLOSH_MAX_MODES);
    if (cfg.model == SLOSH_MODEL_PMSD) {
        cfg.spring_alpha = a.number("alpha", 0.58, false);
        if (cfg.spring_alpha < 0) throw UsageError("--alpha: must be >= 0");
        cfg.spring_order = a.integer("w", 2, 1, SLOSH_SPRING_ORDER_MAX);
    } else if (a.has("alpha") || a.has("w")) {
        throw UsageError("--alpha and --w apply to --model pmsd only");
    }
    return c;
}

slosh_params params_from_args(const Args &a, int n_modes)
{
    slosh_container c;
    slosh_container_water(&c, a.number("radius", 0.049, true), a.number("height", 0.078, true));
    c.density = a.number("density", SLOSH_WATER_DENSITY, true);
    c.kinematic_viscosity = a.number("viscosity", SLOSH_WATER_KINEMATIC_VISCOSITY, true);
    c.gravity = a.number("gravity", SLOSH_G0, true);
    struct Range {
        const char *option, *unit;
        double value, lo, hi;
    };
    const Range ranges[] = {{"radius", "m", c.radius, SLOSH_RADIUS_MIN, SLOSH_RADIUS_MAX},
                            {"density", "kg/m^3", c.density, SLOSH_DENSITY_MIN, SLOSH_DENSITY_MAX},
                            {"viscosity", "m^2/s", c.kinematic_viscosity, SLOSH_KINEMATIC_VISCOSITY_MIN,
                             SLOSH_KINEMATIC_VISCOSITY_MAX},
                            {"gravity", "m/s^2", c.gravity, SLOSH_GRAVITY_MIN, SLOSH_GRAVITY_MAX}};
    for (const Range &r : ranges)
        if (!(r.value >= r.lo && r.value <= r.hi)) {
            std::ostringstream os;
            os << "--" << r.option << " " << r.value << " is outside the physical range " << r.lo << ".." << r.hi
               << " " << r.unit;
            throw UsageError(os.str());
        }
    const double ratio = c.fill_height / c.radius;
    if (ratio < SLOSH_FILL_RATIO_MIN || ratio > SLOSH_FILL_RATIO_MAX) {
        std::ostringstream os;
        os << "h/R = " << ratio << " is outside the model's range " << SLOSH_FILL_RATIO_MIN << ".."
           << SLOSH_FILL_RATIO_MAX;
        throw UsageError(os.str());
    }
    slosh_params p;
    const slosh_status st = slosh_params_compute(&c, n_modes, &p);
    if (st < 0) throw UsageError(std::string("container parameters: ") + slosh_status_str(st));
    if (st == SLOSH_WARN_UNVALIDATED_RANGE)
        std::cerr << "warning: h/R = " << ratio << " is outside the experimentally validated range "
                  << SLOSH_FILL_RATIO_VALIDATED_MIN << ".." << SLOSH_FILL_RATIO_VALIDATED_MAX << "\n";
    return p;
}

}  // namespace slosh
