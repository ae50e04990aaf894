/* Must not compile: MCU (fixed-point) code including the host-only designer. */
#include "slosh/slosh_ctrl_q31.h"
#include "slosh/slosh_qdesign.h"
