/*
 * ctrl_node.h - the firmware controller tick behind LCM (one build per
 * executable: slosh-ctrl-node-double, -float, -fixed).
 *
 * Event-driven, so that the same code runs as its own process over tcpq and
 * inside one process with the simulator over memq:
 *   hello      publishes node_status_t(HELLO) until a ctrl_config_t arrives
 *              (its subscriptions reach the relay before the first hello)
 *   config     validated, the build's controller and session initialised,
 *              node_status_t(READY) with the run id (or FAILED and the status)
 *   setpoint   validated and queued for its tick
 *   step       validated; runs `count` ticks (the session's frame logic: a
 *              queued setpoint, else a plain tick) and publishes one
 *              ctrl_output_t per tick, or one ctrl_output_batch_t when count > 1
 *   finish     node_status_t(DONE) with the counters
 *   silence    no step for `silence_s` of wall time while READY: the simulator
 *              is lost; the node ticks on its own 1 kHz wall clock without
 *              frames, so its session times out into the controller's braked
 *              stop, publishes those outputs until the planners rest, then
 *              node_status_t(LOST)
 * Every rejected message is counted and never used.
 */
#ifndef SLOSH_SIM_CTRL_NODE_H
#define SLOSH_SIM_CTRL_NODE_H

#include <lcm/lcm.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct slosh_ctrl_node slosh_ctrl_node;

/* Subscribes on lcm; NULL if out of memory. silence_s > 0. law_path (may be
 * NULL): a planned law's table (law_file.h), loaded at configuration (a table
 * that does not fit refuses the configuration) and played from tick law_tick
 * (the controller must be at rest then; a refusal is counted as a refused
 * setpoint). */
slosh_ctrl_node *slosh_ctrl_node_create(lcm_t *lcm, double silence_s, const char *law_path, long long law_tick);
void slosh_ctrl_node_destroy(slosh_ctrl_node *n);

/* Work not driven by a message: the periodic hello, silence detection and the
 * braked stop. Call whenever lcm had nothing to handle; now = slosh_node_now(). */
void slosh_ctrl_node_idle(slosh_ctrl_node *n, double now);

/* SLOSH_NODE_* state. */
int slosh_ctrl_node_state(const slosh_ctrl_node *n);

/* Counters: ticks run, messages rejected by validation, setpoints refused by the controller, command timeouts. */
void slosh_ctrl_node_counters(const slosh_ctrl_node *n, long long *ticks, long long *rejected,
                              long long *setpoints_rejected, long long *timeouts);

/* The build of this executable (SLOSH_BUILD_*). */
int slosh_ctrl_node_build(void);

#ifdef __cplusplus
}
#endif
#endif /* SLOSH_SIM_CTRL_NODE_H */
