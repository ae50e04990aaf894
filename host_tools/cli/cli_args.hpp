// cli_args.hpp - option parsing and shared option groups for the slosh tool.
#pragma once

#include "input_error.hpp"

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimate_run.hpp"
#include "slosh/slosh_params.h"

namespace slosh {

// Bad command-line input: the tool prints the message and exits with 2.
// A bad command line (exit code 2).
struct UsageError : InputError {
    using InputError::InputError;
};

// "--name value" options and "--flag" switches; everything is checked
// against the declared names so a typo is an error, not a silent default.
class Args {
public:
    Args(const std::vector<std::string> &argv, const std::set<std::string> &valued,
         const std::set<std::string> &flags);
    bool has(const std::string &name) const { return values_.count(name) || flags_.count(name); }
    std::string str(const std::string &name, const std::string &def) const;
    std::optional<std::string> opt(const std::string &name) const;
    std::string required(const std::string &name) const;
    // Finite number; `positive` also demands > 0.
    double number(const std::string &name, double def, bool positive) const;
    int integer(const std::string &name, int def, int lo, int hi) const;
    bool flag(const std::string &name) const { return flags_.count(name) > 0; }

private:
    std::map<std::string, std::string> values_;
    std::set<std::string> flags_;
};

// A finite number (subnormals included); UsageError naming --name otherwise.
double parse_number(const std::string &name, const std::string &text);
// Exactly `count` comma-separated numbers, no empty element (leading,
// trailing or doubled commas are errors); `shape` names them ("X,Y,Z").
std::vector<double> parse_number_list(const std::string &name, const std::string &text, size_t count,
                                      const char *shape);

// Model/formula names <-> enums.
slosh_model_kind parse_model(const std::string &s);
slosh_height_formula parse_height_formula(const std::string &s);
const char *model_name(slosh_model_kind k);
const char *height_formula_name(slosh_height_formula f);

// The options every estimating command shares.
extern const std::set<std::string> kModelOptions;     // --model --height-formula --modes --alpha --w
extern const std::set<std::string> kContainerOptions; // --radius --height --density --viscosity --gravity

struct ModelChoice {
    EstimateSettings settings;
    int n_modes = 3;
};
ModelChoice model_from_args(const Args &a);

// Container parameters from --radius/--height (defaults: the paper's 49 mm /
// 78 mm) and liquid options. Warns on stderr outside the validated h/R range.
slosh_params params_from_args(const Args &a, int n_modes);

}  // namespace slosh
