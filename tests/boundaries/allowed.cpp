// Control for the boundary probes: allowed includes only (host library and
// the firmware and designer headers it exports); this builds.
#include "estimate_run.hpp"
#include "slosh/slosh_ctrl_q31.h"
#include "slosh/slosh_qdesign.h"

int slosh_boundary_probe_allowed(void) { return 0; }
