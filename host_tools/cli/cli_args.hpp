// cli_args.hpp - the slosh commands' command lines (on CLI11) and the option
// groups they share.
#pragma once

#include "input_error.hpp"

#include <deque>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "estimate_run.hpp"
#include "slosh/slosh_params.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace slosh {

// Bad command-line input: the tool prints the message and exits with 2.
// A bad command line (exit code 2).
struct UsageError : InputError {
    using InputError::InputError;
};

// `slosh <command> --help` (or -h anywhere): `text` goes to standard output, exit code 0.
struct HelpRequested {
    std::string text;
};

// One command's options: "--name value", "--name=value" and "--flag", each at
// most once, long names only; anything undeclared is an error, not a silent
// default. Every registration stores into `value`, which holds the default
// until the option is given, and returns the option for given().
class CommandLine {
public:
    // `help`: the command's usage and description; --help prints it followed
    // by every registered option with its default.
    explicit CommandLine(const char *help);
    ~CommandLine();
    CommandLine(const CommandLine &) = delete;
    CommandLine &operator=(const CommandLine &) = delete;

    // A finite number (subnormals included); `positive` also demands > 0.
    // `default_text` stands for the default in --help when `value` does not.
    CLI::Option *number(const std::string &name, double &value, const std::string &value_name, bool positive,
                        const std::string &default_text = "");
    CLI::Option *integer(const std::string &name, int &value, int lo, int hi, const std::string &value_name,
                         const std::string &default_text = "");
    // A non-empty text (a name, a file, a comma list).
    CLI::Option *text(const std::string &name, std::string &value, const std::string &value_name,
                      const std::string &default_text = "");
    // As text(), and missing is an error.
    CLI::Option *required(const std::string &name, std::string &value, const std::string &value_name);
    CLI::Option *flag(const std::string &name, bool &value);

    // Throws HelpRequested or UsageError.
    void parse(const std::vector<std::string> &argv);
    std::string help() const;

private:
    CLI::Option *valued(const std::string &name, const std::string &value_name, const std::string &default_text,
                        std::function<void(const std::string &)> store);

    std::unique_ptr<CLI::App> app_;
    const char *help_;
    std::deque<std::string> raw_;                 // the options' texts as given
    std::vector<std::function<void()>> convert_;  // raw_ -> the commands' values, in registration order
    std::vector<const CLI::Option *> required_;
};

// The option was on the command line.
bool given(const CLI::Option *option);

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

struct ModelChoice {
    EstimateSettings settings;
    int n_modes = 3;
};

// --model --height-formula --modes --alpha --w, shared by the estimating commands.
class ModelOptions {
public:
    explicit ModelOptions(CommandLine &cl);
    // The first of these options given, as "--model", or "" if none was.
    std::string first_given() const;
    // The model they choose; UsageError for a combination that does not exist.
    ModelChoice choice() const;

private:
    std::string model_ = "pmd", formula_;
    int modes_ = 3, w_ = 2;
    double alpha_ = 0.58;
    std::vector<const CLI::Option *> options_;
};

// --liquid-rotation container|viscous|none and --spin-up-time T (viscous only):
// how the liquid turns about the container axis (slosh_liquid.h).
class LiquidOptions {
public:
    explicit LiquidOptions(CommandLine &cl);
    // The first of these options given, or "".
    std::string first_given() const;
    // The configuration; UsageError for an unknown name or --spin-up-time without viscous.
    slosh_liquid_config choice() const;

private:
    std::string rotation_ = "container";
    double spin_up_ = 0;
    std::vector<const CLI::Option *> options_;
};

const char *liquid_rotation_name(slosh_liquid_rotation r);

// --radius --height (the paper's 49 mm / 78 mm) --density --viscosity --gravity
// (water at 20 degC, standard gravity).
class ContainerOptions {
public:
    explicit ContainerOptions(CommandLine &cl);
    // The container's parameters for `n_modes` modes; UsageError outside the
    // physical ranges or the model's h/R range, a warning on stderr outside
    // the validated h/R range.
    slosh_params params(int n_modes) const;

private:
    double radius_ = SLOSH_PAPER_RADIUS, height_ = SLOSH_PAPER_FILL_HEIGHT, density_ = SLOSH_WATER_DENSITY,
           viscosity_ = SLOSH_WATER_KINEMATIC_VISCOSITY, gravity_ = SLOSH_G0;
};

}  // namespace slosh
