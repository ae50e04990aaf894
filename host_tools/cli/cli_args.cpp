// cli_args.cpp - option parsing (see header).
#include "cli_args.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <sstream>

#include <CLI/CLI.hpp>

#include "motion_csv.hpp"
#include "text_escape.hpp"

namespace slosh {

CommandLine::CommandLine(const char *help) : app_(std::make_unique<CLI::App>()), help_(help)
{
    app_->set_help_flag();  // --help prints help_ and the option list (parse())
    app_->allow_extras(false);
}

CommandLine::~CommandLine() = default;

namespace {

std::string shown(double v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}

}  // namespace

CLI::Option *CommandLine::valued(const std::string &name, const std::string &value_name,
                                 const std::string &default_text, std::function<void(const std::string &)> store)
{
    // CLI11 only collects the text; it is converted after the whole command
    // line has been checked, so a typo is reported before a bad number.
    raw_.emplace_back();
    std::string &raw = raw_.back();
    CLI::Option *o = app_->add_option("--" + name, raw)->type_name(value_name)->default_str(default_text);
    convert_.push_back([o, &raw, store] {
        if (o->count()) store(raw);
    });
    return o;
}

CLI::Option *CommandLine::number(const std::string &name, double &value, const std::string &value_name,
                                 bool positive, const std::string &default_text)
{
    auto store = [&value, name, positive](const std::string &s) {
        const double v = parse_number(name, s);
        if (positive && !(v > 0)) throw UsageError("--" + name + ": must be positive, got " + printable(s));
        value = v;
    };
    return valued(name, value_name, default_text.empty() ? shown(value) : default_text, store);
}

CLI::Option *CommandLine::integer(const std::string &name, int &value, int lo, int hi, const std::string &value_name,
                                  const std::string &default_text)
{
    auto store = [&value, name, lo, hi](const std::string &s) {
        const char *b = s.c_str();
        char *end = nullptr;
        errno = 0;
        const long v = std::strtol(b, &end, 10);
        if (s.empty() || end == b || end != b + s.size() || errno == ERANGE)
            throw UsageError("--" + name + ": not an integer: '" + printable(s) + "'");
        if (v < lo || v > hi) {
            std::ostringstream os;
            os << "--" << name << ": must be in " << lo << ".." << hi << ", got " << v;
            throw UsageError(os.str());
        }
        value = static_cast<int>(v);
    };
    return valued(name, value_name, default_text.empty() ? std::to_string(value) : default_text, store);
}

CLI::Option *CommandLine::text(const std::string &name, std::string &value, const std::string &value_name,
                               const std::string &default_text)
{
    auto store = [&value, name](const std::string &s) {
        if (s.empty()) throw UsageError("option --" + name + " needs a value");
        value = s;
    };
    return valued(name, value_name, !default_text.empty() ? default_text : !value.empty() ? value : "none", store);
}

CLI::Option *CommandLine::required(const std::string &name, std::string &value, const std::string &value_name)
{
    CLI::Option *o = text(name, value, value_name, "required");
    required_.push_back(o);
    return o;
}

CLI::Option *CommandLine::flag(const std::string &name, bool &value)
{
    return app_->add_flag("--" + name, value)->default_str("off");
}

std::string CommandLine::help() const
{
    std::string out = help_;
    out += "\noptions (default):\n";
    for (const CLI::Option *o : app_->get_options()) {
        std::string left = "  " + o->get_name();
        if (o->get_expected_max() > 0) left += " " + o->get_type_name();
        if (left.size() < 26) left.resize(26, ' ');
        out += left + " " + o->get_default_str() + "\n";
    }
    return out;
}

void CommandLine::parse(const std::vector<std::string> &argv)
{
    for (const auto &a : argv)
        if (a == "--help" || a == "-h") throw HelpRequested{help()};
    // What CLI11 would let through: a value given to a flag ("--json=false"),
    // a bare "--" (the end of the options: nothing may follow here).
    bool value_next = false;
    for (const auto &a : argv) {
        if (value_next) {
            value_next = false;
            continue;
        }
        if (a == "--") throw UsageError("unexpected argument '--'");
        if (a.compare(0, 2, "--") != 0) continue;
        const size_t eq = a.find('=');
        const CLI::Option *o = app_->get_option_no_throw(a.substr(0, eq));
        if (!o) continue;
        const bool is_flag = o->get_expected_max() == 0;
        if (is_flag && eq != std::string::npos) throw UsageError("option " + o->get_name() + " takes no value");
        value_next = !is_flag && eq == std::string::npos;
    }
    std::vector<std::string> reversed(argv.rbegin(), argv.rend());  // CLI11 takes them from the back
    try {
        app_->parse(reversed);
    } catch (const CLI::ExtrasError &) {
        const std::vector<std::string> rest = app_->remaining();
        const std::string first = rest.empty() ? std::string() : rest.front();
        if (first.size() > 2 && first.compare(0, 2, "--") == 0)
            throw UsageError("unknown option " + printable(first.substr(0, first.find('='))) + " (see --help)");
        throw UsageError("unexpected argument '" + printable(first) + "'");
    } catch (const CLI::ArgumentMismatch &e) {
        // "--name: ..." : the option was given twice, or without its value.
        const std::string what = e.what();
        const std::string name = what.substr(0, what.find(':'));
        const CLI::Option *o = name.compare(0, 2, "--") == 0 ? app_->get_option_no_throw(name) : nullptr;
        if (!o) throw UsageError(printable(what));
        throw UsageError("option " + name + (o->count() > 1 ? " given twice" : " needs a value"));
    } catch (const CLI::ParseError &e) {
        throw UsageError(printable(e.what()));
    }
    for (const CLI::Option *o : app_->get_options())
        if (o->count() > 1) throw UsageError("option " + o->get_name() + " given twice");
    for (const CLI::Option *o : required_)
        if (!o->count()) throw UsageError("missing required option " + o->get_name());
    for (const auto &convert : convert_) convert();
}

bool given(const CLI::Option *option) { return option->count() > 0; }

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

const char *liquid_rotation_name(slosh_liquid_rotation r)
{
    switch (r) {
    case SLOSH_LIQUID_CONTAINER: return "container";
    case SLOSH_LIQUID_VISCOUS: return "viscous";
    case SLOSH_LIQUID_NONE: return "none";
    default: return "?";
    }
}

LiquidOptions::LiquidOptions(CommandLine &cl)
{
    options_ = {cl.text("liquid-rotation", rotation_, "R"),
                cl.number("spin-up-time", spin_up_, "T", true, "R^2/nu (--liquid-rotation viscous)")};
}

std::string LiquidOptions::first_given() const
{
    for (const CLI::Option *o : options_)
        if (given(o)) return o->get_name();
    return "";
}

slosh_liquid_config LiquidOptions::choice() const
{
    slosh_liquid_config c{SLOSH_LIQUID_CONTAINER, 0.0};
    if (rotation_ == "container") c.rotation = SLOSH_LIQUID_CONTAINER;
    else if (rotation_ == "viscous") c.rotation = SLOSH_LIQUID_VISCOUS;
    else if (rotation_ == "none") c.rotation = SLOSH_LIQUID_NONE;
    else throw UsageError("--liquid-rotation: unknown '" + printable(rotation_) + "' (container, viscous, none)");
    if (given(options_[1])) {
        if (c.rotation != SLOSH_LIQUID_VISCOUS) throw UsageError("--spin-up-time goes with --liquid-rotation viscous");
        c.spin_up_time = spin_up_;
    }
    return c;
}

ModelOptions::ModelOptions(CommandLine &cl)
{
    options_ = {cl.text("model", model_, "M"), cl.text("height-formula", formula_, "F", "pmsd; pen-tan for --model pen"),
                cl.integer("modes", modes_, 1, SLOSH_MAX_MODES, "N"),
                cl.number("alpha", alpha_, "A", false, "0.58 (--model pmsd)"),
                cl.integer("w", w_, 1, SLOSH_SPRING_ORDER_MAX, "W", "2 (--model pmsd)")};
}

std::string ModelOptions::first_given() const
{
    for (const CLI::Option *o : options_)
        if (given(o)) return o->get_name();
    return "";
}

ModelChoice ModelOptions::choice() const
{
    ModelChoice c;
    slosh_estimator_config &cfg = c.settings.config;
    cfg.model = parse_model(model_);
    const bool pen = cfg.model == SLOSH_MODEL_PEN;
    cfg.formula = parse_height_formula(formula_.empty() ? (pen ? "pen-tan" : "pmsd") : formula_);
    if (slosh_height_check(cfg.model, cfg.formula) != SLOSH_OK)
        throw UsageError(std::string("--height-formula ") + height_formula_name(cfg.formula) +
                         " is not defined for --model " + model_name(cfg.model) +
                         (pen ? " (use pen-tan, pen-tan-xy, pen-rad or pen-vert)" : " (use pmsd, l, nl or lp)"));
    c.n_modes = modes_;
    if (cfg.model == SLOSH_MODEL_PMSD) {
        if (alpha_ < 0) throw UsageError("--alpha: must be >= 0");
        cfg.spring_alpha = alpha_;
        cfg.spring_order = w_;
    } else if (given(options_[3]) || given(options_[4])) {
        throw UsageError("--alpha and --w apply to --model pmsd only");
    }
    return c;
}

ContainerOptions::ContainerOptions(CommandLine &cl)
{
    cl.number("radius", radius_, "R", true);
    cl.number("height", height_, "H", true);
    cl.number("density", density_, "RHO", true);
    cl.number("viscosity", viscosity_, "NU", true);
    cl.number("gravity", gravity_, "G", true);
}

slosh_params ContainerOptions::params(int n_modes) const
{
    slosh_container c;
    slosh_container_water(&c, radius_, height_);
    c.density = density_;
    c.kinematic_viscosity = viscosity_;
    c.gravity = gravity_;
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
