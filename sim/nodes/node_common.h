/*
 * node_common.h - what every simulation node does the same way: which LCM
 * URLs it accepts, waiting for traffic with a deadline, the monotonic clock.
 */
#ifndef SLOSH_SIM_NODE_COMMON_H
#define SLOSH_SIM_NODE_COMMON_H

#include <stddef.h>

#include <lcm/lcm.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Channels of the simulation. */
#define SLOSH_CH_CONFIG "SLOSH_CTRL_CONFIG"
#define SLOSH_CH_SETPOINT "SLOSH_SETPOINT"
#define SLOSH_CH_STEP "SLOSH_STEP"
#define SLOSH_CH_OUTPUT "SLOSH_CTRL_OUTPUT"
#define SLOSH_CH_OUTPUT_BATCH "SLOSH_CTRL_OUTPUT_BATCH"
#define SLOSH_CH_ARM_COMMAND "SLOSH_ARM_COMMAND"
#define SLOSH_CH_ARM_STATE "SLOSH_ARM_STATE"
#define SLOSH_CH_LIQUID "SLOSH_LIQUID_STATE"
#define SLOSH_CH_STATUS "SLOSH_NODE_STATUS"

/* Node states of node_status_t. */
enum { SLOSH_NODE_HELLO = 0, SLOSH_NODE_READY = 1, SLOSH_NODE_DONE = 2, SLOSH_NODE_FAILED = 3, SLOSH_NODE_LOST = 4 };
/* Roles and builds of node_status_t. */
enum { SLOSH_ROLE_CTRL = 1, SLOSH_ROLE_ARM_SIM = 2, SLOSH_ROLE_RENDER = 3 };
enum { SLOSH_BUILD_DOUBLE = 0, SLOSH_BUILD_FLOAT = 1, SLOSH_BUILD_FIXED = 2 };

/* 1 if the URL is one the project uses: tcpq://127.0.0.1:PORT (numeric
 * loopback only), memq://, or file://PATH; else 0 with the reason in why.
 * The default multicast URL (an empty string or udpm://) is always refused. */
int slosh_node_url_allowed(const char *url, char *why, size_t why_size);

/* Creates the LCM instance for an allowed URL (NULL otherwise, reason in why)
 * and turns Nagle's algorithm off on its socket when it has one. */
lcm_t *slosh_node_lcm_create(const char *url, char *why, size_t why_size);

/* Handles at most one LCM message within `seconds`. Returns 1 if one was
 * handled, 0 on timeout, -1 if the connection is gone (checked before
 * waiting: lcm_handle_timeout must not run on a closed provider). */
int slosh_node_handle(lcm_t *lcm, double seconds);

/* Monotonic wall clock [s]. */
double slosh_node_now(void);

#ifdef __cplusplus
}
#endif
#endif /* SLOSH_SIM_NODE_COMMON_H */
