// Must not compile: host-library code including the command-line layer.
#include "estimate_run.hpp"
#include "cli_args.hpp"
