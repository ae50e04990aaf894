/*
 * msg_check.h - validation of every received LCM message before use.
 *
 * LCM's generated decoders check the buffer length and the type fingerprint;
 * these check the content: every real finite, counts and enumerations in
 * range, quaternions unit, ticks non-negative. Each returns NULL when the
 * message may be used, else a short reason (static text) for the count and
 * the log. The messages are all fixed-size (no decoder allocates).
 */
#ifndef SLOSH_SIM_MSG_CHECK_H
#define SLOSH_SIM_MSG_CHECK_H

#include "lcmtypes/slosh_arm_joint_command_t.h"
#include "lcmtypes/slosh_arm_state_t.h"
#include "lcmtypes/slosh_ctrl_config_t.h"
#include "lcmtypes/slosh_ctrl_output_batch_t.h"
#include "lcmtypes/slosh_ctrl_output_t.h"
#include "lcmtypes/slosh_liquid_state_t.h"
#include "lcmtypes/slosh_node_status_t.h"
#include "lcmtypes/slosh_setpoint_t.h"
#include "lcmtypes/slosh_step_t.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SLOSH_MSG_MAX_CONTAINERS 8
#define SLOSH_MSG_MAX_MODES 5
#define SLOSH_MSG_MAX_BATCH 100
#define SLOSH_MSG_MAX_TICK 4000000000LL /* about 46 days at 1 kHz */

const char *slosh_msg_check_setpoint(const slosh_setpoint_t *m);
const char *slosh_msg_check_ctrl_config(const slosh_ctrl_config_t *m);
const char *slosh_msg_check_step(const slosh_step_t *m);
const char *slosh_msg_check_ctrl_output(const slosh_ctrl_output_t *m);
const char *slosh_msg_check_ctrl_output_batch(const slosh_ctrl_output_batch_t *m);
const char *slosh_msg_check_arm_joint_command(const slosh_arm_joint_command_t *m);
const char *slosh_msg_check_arm_state(const slosh_arm_state_t *m);
const char *slosh_msg_check_liquid_state(const slosh_liquid_state_t *m);
const char *slosh_msg_check_node_status(const slosh_node_status_t *m);

/* utime must be tick * 1000 at the 1 kHz tick: the simulator's clock. */
int slosh_msg_time_consistent(int64_t utime, int64_t tick, double dt);

#ifdef __cplusplus
}
#endif
#endif /* SLOSH_SIM_MSG_CHECK_H */
