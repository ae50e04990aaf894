/* Must not compile: firmware code including a host-tool header. */
#include "slosh/slosh_estimator.h"
#include "estimate_run.hpp"
