/* msg_check.c - content checks of the received LCM messages (see header). */
#include "msg_check.h"

#include <math.h>
#include <stddef.h>

#include "slosh/slosh_ctrl_flags.h"

static int all_finite(const double *v, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(v[i])) return 0;
    return 1;
}

static int tick_ok(int64_t utime, int64_t tick)
{
    return tick >= 0 && tick <= SLOSH_MSG_MAX_TICK && utime >= 0 && utime <= SLOSH_MSG_MAX_TICK * 1000000;
}

/* |q| within 1e-6 of 1 (the senders normalise). */
static int unit_quat(const double q[4])
{
    if (!all_finite(q, 4)) return 0;
    const double n = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    return fabs(n - 1.0) < 1e-6;
}

static const char *limits_check(const slosh_limits_t *l)
{
    const double v[4] = {l->vel, l->acc, l->jerk, l->snap};
    if (!all_finite(v, 4)) return "non-finite limit";
    if (!(l->vel > 0 && l->acc > 0 && l->jerk > 0 && l->snap >= 0)) return "limit not positive";
    return NULL;
}

/* Bounds far outside any arm or container: a value beyond them is corrupt. */
#define POS_MAX 100.0   /* m */
#define RATE_MAX 1e6    /* any derivative */

static int within(const double *v, size_t n, double bound)
{
    for (size_t i = 0; i < n; ++i)
        if (!(fabs(v[i]) <= bound)) return 0;
    return 1;
}

const char *slosh_msg_check_setpoint(const slosh_setpoint_t *m)
{
    if (!tick_ok(m->utime, m->tick)) return "tick or time out of range";
    if (!all_finite(m->target, 3) || !isfinite(m->gamma)) return "non-finite target";
    if (!within(m->target, 3, POS_MAX) || !(fabs(m->gamma) <= 1e3)) return "target out of range";
    const char *r = limits_check(&m->lin);
    if (r == NULL) r = limits_check(&m->rot);
    if (r != NULL) return r;
    if (m->tilt != 0 && m->tilt != 1) return "tilt not 0 or 1";
    return NULL;
}

const char *slosh_msg_check_ctrl_config(const slosh_ctrl_config_t *m)
{
    const slosh_container_t *c = &m->container;
    const double reals[] = {m->dt, c->radius, c->fill_height, c->density, c->kinematic_viscosity, c->gravity,
                            m->gamma_max, m->tilt_max, m->centre_height, m->rim_height, m->initial_gamma};
    if (m->utime < 0 || m->run_id <= 0) return "time or run id out of range";
    if (!all_finite(reals, sizeof reals / sizeof reals[0]) || !all_finite(m->workspace_min, 3) ||
        !all_finite(m->workspace_max, 3) || !all_finite(m->initial_position, 3) ||
        !all_finite(&m->container_offset[0][0], 3 * SLOSH_MSG_MAX_CONTAINERS))
        return "non-finite value";
    if (!(m->dt >= 1e-5 && m->dt <= 0.1)) return "dt out of range";
    if (!(c->radius > 0 && c->fill_height > 0 && c->density > 0 && c->kinematic_viscosity > 0 && c->gravity > 0))
        return "container value not positive";
    if (!within(m->workspace_min, 3, POS_MAX) || !within(m->workspace_max, 3, POS_MAX) ||
        !within(m->initial_position, 3, POS_MAX) || !within(&m->container_offset[0][0], 24, 10.0))
        return "position out of range";
    const char *r = limits_check(&m->lin);
    if (r == NULL) r = limits_check(&m->rot);
    if (r != NULL) return r;
    if (m->lin_order != 3 && m->lin_order != 4) return "lin_order not 3 or 4";
    if (m->zero_mode_periods < 0 || m->zero_mode_periods > 10) return "zero_mode_periods out of range";
    if (m->centre_at_pendulum != 0 && m->centre_at_pendulum != 1) return "centre_at_pendulum not 0 or 1";
    if (m->timeout_ticks < 1 || m->timeout_ticks > 100000) return "timeout_ticks out of range";
    if (m->n_containers < 1 || m->n_containers > SLOSH_MSG_MAX_CONTAINERS) return "n_containers out of range";
    return NULL;
}

const char *slosh_msg_check_step(const slosh_step_t *m)
{
    if (!tick_ok(m->utime, m->tick)) return "tick or time out of range";
    if (m->run_id <= 0) return "run id not positive";
    if (m->count < 1 || m->count > SLOSH_MSG_MAX_BATCH) return "count out of range";
    if (m->finish != 0 && m->finish != 1) return "finish not 0 or 1";
    return NULL;
}

const char *slosh_msg_check_ctrl_output(const slosh_ctrl_output_t *m)
{
    if (!tick_ok(m->utime, m->tick)) return "tick or time out of range";
    const double *groups[] = {m->position, m->velocity, m->acceleration, m->omega, m->domega, m->centre};
    for (size_t g = 0; g < sizeof groups / sizeof groups[0]; ++g)
        if (!all_finite(groups[g], 3)) return "non-finite output";
    const double scalars[] = {m->gamma, m->dgamma, m->ddgamma, m->tilt, m->eta_pmd, m->eta_pen};
    if (!all_finite(scalars, 6) || !all_finite(m->eta_predicted, SLOSH_MSG_MAX_CONTAINERS)) return "non-finite output";
    if (!within(m->position, 3, POS_MAX) || !within(m->centre, 3, POS_MAX)) return "position out of range";
    if (!within(m->velocity, 3, RATE_MAX) || !within(m->acceleration, 3, RATE_MAX) || !within(m->omega, 3, RATE_MAX) ||
        !within(m->domega, 3, RATE_MAX))
        return "rate out of range";
    if (!unit_quat(m->quat)) return "quaternion not unit";
    if (m->n_containers < 1 || m->n_containers > SLOSH_MSG_MAX_CONTAINERS) return "n_containers out of range";
    if (m->session_action < 0 || m->session_action > 2) return "session_action out of range";
    if (m->flags < 0 || ((unsigned)m->flags & ~(unsigned)SLOSH_CTRL_ALL_FLAGS) != 0) return "unknown flags";
    return NULL;
}

const char *slosh_msg_check_ctrl_output_batch(const slosh_ctrl_output_batch_t *m)
{
    if (!tick_ok(m->utime, m->tick)) return "tick or time out of range";
    if (m->count < 1 || m->count > SLOSH_MSG_MAX_BATCH) return "count out of range";
    for (int i = 0; i < m->count; ++i) {
        const char *r = slosh_msg_check_ctrl_output(&m->out[i]);
        if (r != NULL) return r;
        if (m->out[i].tick != m->tick + i) return "ticks of the batch not consecutive";
    }
    return NULL;
}

const char *slosh_msg_check_arm_joint_command(const slosh_arm_joint_command_t *m)
{
    if (!tick_ok(m->utime, m->tick)) return "tick or time out of range";
    if (!all_finite(m->q, 6) || !all_finite(m->qd, 6) || !all_finite(m->tray_position, 3)) return "non-finite value";
    if (!within(m->q, 6, 100.0) || !within(m->qd, 6, RATE_MAX)) return "joint out of range";
    if (!unit_quat(m->tray_quat)) return "quaternion not unit";
    if (m->ik_status < 0 || m->ik_status > 3 || m->ik_joint < 0 || m->ik_joint > 6) return "ik status out of range";
    return NULL;
}

const char *slosh_msg_check_arm_state(const slosh_arm_state_t *m)
{
    if (!tick_ok(m->utime, m->tick)) return "tick or time out of range";
    if (!all_finite(m->q, 6) || !all_finite(m->qd, 6) || !all_finite(m->qdd, 6)) return "non-finite joint";
    const double *groups[] = {m->tray_position, m->tray_velocity, m->tray_acceleration, m->tray_omega, m->tray_domega};
    for (size_t g = 0; g < sizeof groups / sizeof groups[0]; ++g)
        if (!all_finite(groups[g], 3) || !within(groups[g], 3, RATE_MAX)) return "non-finite or out-of-range tray motion";
    if (!within(m->q, 6, 100.0)) return "joint out of range";
    if (!unit_quat(m->tray_quat)) return "quaternion not unit";
    if (!isfinite(m->tracking_error_m) || !isfinite(m->tracking_error_rad) || m->tracking_error_m < 0 ||
        m->tracking_error_rad < 0)
        return "tracking error out of range";
    for (int j = 0; j < 6; ++j)
        if (m->joint_flags[j] < 0 || m->joint_flags[j] >= 16) return "unknown joint flags";
    if (m->stopping != 0 && m->stopping != 1) return "stopping not 0 or 1";
    return NULL;
}

const char *slosh_msg_check_liquid_state(const slosh_liquid_state_t *m)
{
    if (!tick_ok(m->utime, m->tick)) return "tick or time out of range";
    if (m->n_containers < 1 || m->n_containers > SLOSH_MSG_MAX_CONTAINERS) return "n_containers out of range";
    if (m->n_modes < 1 || m->n_modes > SLOSH_MSG_MAX_MODES) return "n_modes out of range";
    if (!all_finite(m->eta, 8) || !all_finite(&m->eta_mode[0][0], 40) || !all_finite(&m->mode_state[0][0], 160) ||
        !all_finite(&m->container_position[0][0], 24))
        return "non-finite value";
    for (int i = 0; i < m->n_containers; ++i)
        if (!unit_quat(m->container_quat[i])) return "quaternion not unit";
    return NULL;
}

const char *slosh_msg_check_node_status(const slosh_node_status_t *m)
{
    if (m->utime < 0 || m->run_id < 0) return "time or run id out of range";
    if (m->role < 1 || m->role > 3) return "role out of range";
    if (m->build < -1 || m->build > 2) return "build out of range";
    if (m->state < 0 || m->state > 4) return "state out of range";
    if (m->ticks < 0 || m->rejected < 0 || m->setpoints_rejected < 0 || m->timeouts < 0) return "negative counter";
    return NULL;
}

int slosh_msg_time_consistent(int64_t utime, int64_t tick, double dt)
{
    const double t_us = (double)tick * dt * 1e6;
    return fabs((double)utime - t_us) < 0.5 + 1e-9 * t_us;
}
