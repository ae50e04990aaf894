/* ctrl_node.c - the controller tick of one build behind LCM (see header). */
#define _POSIX_C_SOURCE 200809L
#include "ctrl_node.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "law_file.h"
#include "msg_check.h"
#include "node_common.h"
#include "slosh/slosh_ctrl.h"
#include "slosh/slosh_estimator.h"
#include "slosh/slosh_excitation.h"
#include "slosh/slosh_rotation.h"
#include "slosh/slosh_session_link.h"
#ifdef SLOSH_NODE_FIXED
#include "slosh/slosh_ctrl_q31.h"
#include "slosh/slosh_qdesign.h"
#endif

#define QUEUE_MAX 64          /* setpoints waiting for their tick */
#define HELLO_PERIOD_S 0.05
#define REST_TICKS_AFTER_STOP 200 /* ticks at rest before the lost node reports */
#define LOST_TICKS_MAX 120000     /* a braked stop longer than this is a failure */

int slosh_ctrl_node_build(void)
{
#if defined(SLOSH_NODE_FIXED)
    return SLOSH_BUILD_FIXED;
#elif defined(SLOSH_REAL_DOUBLE) && SLOSH_REAL_DOUBLE
    return SLOSH_BUILD_DOUBLE;
#else
    return SLOSH_BUILD_FLOAT;
#endif
}

/* The predictor of one further container on the tray: the same PMD N = 3
 * estimator as the tick's, fed the commanded motion at its offset. */
typedef struct {
    double offset[3]; /* tray frame, relative to the controlled container [m] */
#ifdef SLOSH_NODE_FIXED
    slosh_estimator_q31 est;
    slosh_qdesign_units units;
#else
    slosh_estimator est;
#endif
    double eta;
} extra_container;

struct slosh_ctrl_node {
    lcm_t *lcm;
    double silence_s;
    int state;
    int64_t run_id;
    double dt;
    double last_hello, last_step;
    int64_t next_tick;
    int n_containers;
    extra_container extra[SLOSH_MSG_MAX_CONTAINERS];
    slosh_session_link link;
    slosh_ctrl_config cfg; /* the build's float configuration (double for the fixed build's designer) */
#ifdef SLOSH_NODE_FIXED
    slosh_ctrl_q31 ctrl;
    slosh_ctrl_q31_config qcfg;
#else
    slosh_ctrl ctrl;
#endif
    slosh_setpoint_t queue[QUEUE_MAX];
    int queued;
    long long ticks, rejected, setpoints_rejected;
    long lost_ticks, rest_ticks;
    slosh_ctrl_output_batch_t batch; /* large: kept off the stack */
    const char *law_path;      /* a planned law to play from tick law_tick, or NULL */
    long long law_tick;
    slosh_law_knot *law_knots; /* the build's table (the fixed one designed from the double one) */
    slosh_law law;
#ifdef SLOSH_NODE_FIXED
    slosh_law_q31_knot *law_q31_knots;
    slosh_law_q31 law_q31;
#endif
    slosh_ctrl_config_t_subscription_t *sub_config;
    slosh_setpoint_t_subscription_t *sub_setpoint;
    slosh_step_t_subscription_t *sub_step;
};

static void publish_status(slosh_ctrl_node *n, int status)
{
    slosh_node_status_t s;
    memset(&s, 0, sizeof s);
    s.utime = (int64_t)llround((double)n->next_tick * n->dt * 1e6);
    s.run_id = n->run_id;
    s.role = SLOSH_ROLE_CTRL;
    s.build = (int8_t)slosh_ctrl_node_build();
    s.state = (int8_t)n->state;
    s.status = status;
    s.ticks = n->ticks;
    s.rejected = n->rejected;
    s.setpoints_rejected = n->setpoints_rejected;
    s.timeouts = n->link.timeouts;
    slosh_node_status_t_publish(n->lcm, SLOSH_CH_STATUS, &s);
}

static void reject(slosh_ctrl_node *n, const char *channel, const char *why)
{
    ++n->rejected;
    fprintf(stderr, "slosh-ctrl-node: %s message rejected: %s\n", channel, why);
}

/* ---- the build's tick ---------------------------------------------------- */

static void to_setpoint(const slosh_setpoint_t *m, slosh_setpoint *sp)
{
    for (int i = 0; i < 3; ++i) sp->target[i] = (slosh_real)m->target[i];
    sp->gamma = (slosh_real)m->gamma;
    sp->lin = (slosh_limits){(slosh_real)m->lin.vel, (slosh_real)m->lin.acc, (slosh_real)m->lin.jerk,
                             (slosh_real)m->lin.snap};
    sp->rot = (slosh_limits){(slosh_real)m->rot.vel, (slosh_real)m->rot.acc, (slosh_real)m->rot.jerk,
                             (slosh_real)m->rot.snap};
    sp->tilt = m->tilt;
}

/* One tick of the build with the session's action; *out in SI units (double
 * fields of the message). Returns the setpoint's status. */
static slosh_status build_tick(slosh_ctrl_node *n, slosh_session_action action, const slosh_setpoint *sp,
                               slosh_ctrl_output *out)
{
#ifdef SLOSH_NODE_FIXED
    slosh_setpoint_q31 q;
    slosh_ctrl_q31_output qo;
    slosh_status st = SLOSH_OK;
    switch (action) {
    case SLOSH_SESSION_SETPOINT:
        slosh_qdesign_setpoint(sp, &n->qcfg, &q);
        st = slosh_session_link_result(&n->link, slosh_ctrl_q31_step(&n->ctrl, &q, &qo));
        break;
    case SLOSH_SESSION_STOP:
        slosh_ctrl_q31_stop_setpoint(&n->ctrl, &q);
        slosh_ctrl_q31_step(&n->ctrl, &q, &qo);
        break;
    default:
        slosh_ctrl_q31_step(&n->ctrl, NULL, &qo);
    }
    slosh_qdesign_output_to_real(&n->qcfg, &qo, out);
    return st;
#else
    slosh_setpoint stop;
    switch (action) {
    case SLOSH_SESSION_SETPOINT:
        return slosh_session_link_result(&n->link, slosh_ctrl_step(&n->ctrl, sp, out));
    case SLOSH_SESSION_STOP:
        slosh_ctrl_stop_setpoint(&n->ctrl, &stop);
        slosh_ctrl_step(&n->ctrl, &stop, out);
        return SLOSH_OK;
    default:
        return slosh_ctrl_step(&n->ctrl, NULL, out);
    }
#endif
}

/* Body-frame excitation of the container at `offset` (tray frame) under the
 * commanded motion of the controlled container. */
static slosh_status offset_excitation(const slosh_ctrl_output *o, const double offset[3], double g,
                                      double acc[3], double rot[9], double wb[3], double dwb[3])
{
    double r[3], w[3], dw[3];
    for (int i = 0; i < 3; ++i) {
        r[i] = (double)o->rot[3 * i] * offset[0] + (double)o->rot[3 * i + 1] * offset[1] +
               (double)o->rot[3 * i + 2] * offset[2];
        w[i] = (double)o->omega[i];
        dw[i] = (double)o->domega[i];
    }
    const double wr[3] = {w[1] * r[2] - w[2] * r[1], w[2] * r[0] - w[0] * r[2], w[0] * r[1] - w[1] * r[0]};
    const double wwr[3] = {w[1] * wr[2] - w[2] * wr[1], w[2] * wr[0] - w[0] * wr[2], w[0] * wr[1] - w[1] * wr[0]};
    const double dwr[3] = {dw[1] * r[2] - dw[2] * r[1], dw[2] * r[0] - dw[0] * r[2], dw[0] * r[1] - dw[1] * r[0]};
    for (int i = 0; i < 3; ++i) acc[i] = (double)o->acceleration[i] + dwr[i] + wwr[i];
    for (int i = 0; i < 9; ++i) rot[i] = (double)o->rot[i];
    for (int i = 0; i < 3; ++i) {
        wb[i] = rot[i] * w[0] + rot[3 + i] * w[1] + rot[6 + i] * w[2];
        dwb[i] = rot[i] * dw[0] + rot[3 + i] * dw[1] + rot[6 + i] * dw[2];
    }
    (void)g;
    return SLOSH_OK;
}

static void step_extra(slosh_ctrl_node *n, const slosh_ctrl_output *o)
{
    const double g = (double)n->cfg.container.gravity;
    for (int k = 1; k < n->n_containers; ++k) {
        extra_container *x = &n->extra[k];
        double acc[3], rot[9], wb[3], dwb[3];
        offset_excitation(o, x->offset, g, acc, rot, wb, dwb);
#ifdef SLOSH_NODE_FIXED
        slosh_excitation e;
        slosh_excitation_q31 qe;
        int32_t eta;
        if (slosh_excitation_from_matrix(&e, acc, rot, wb, dwb, g) == SLOSH_OK &&
            slosh_qdesign_excitation(&x->units, &e, &qe) == SLOSH_OK && slosh_estimator_q31_step(&x->est, &qe) == SLOSH_OK &&
            slosh_estimator_q31_height(&x->est, &eta, NULL) == SLOSH_OK)
            x->eta = slosh_qdesign_length_to_m(&x->units, eta);
#else
        slosh_real a[3], R[9], w[3], dw[3], eta;
        for (int i = 0; i < 3; ++i) {
            a[i] = (slosh_real)acc[i];
            w[i] = (slosh_real)wb[i];
            dw[i] = (slosh_real)dwb[i];
        }
        for (int i = 0; i < 9; ++i) R[i] = (slosh_real)rot[i];
        slosh_excitation e;
        if (slosh_excitation_from_matrix(&e, a, R, w, dw, (slosh_real)g) == SLOSH_OK &&
            slosh_estimator_step(&x->est, &e) == SLOSH_OK && slosh_estimator_height(&x->est, &eta, NULL) == SLOSH_OK)
            x->eta = (double)eta;
#endif
    }
}

static void to_message(const slosh_ctrl_node *n, int64_t tick, const slosh_ctrl_output *o, slosh_status st,
                       slosh_session_action action, slosh_ctrl_output_t *m)
{
    memset(m, 0, sizeof *m);
    m->tick = tick;
    m->utime = (int64_t)llround((double)tick * n->dt * 1e6);
    for (int i = 0; i < 3; ++i) {
        m->position[i] = (double)o->position[i];
        m->velocity[i] = (double)o->velocity[i];
        m->acceleration[i] = (double)o->acceleration[i];
        m->omega[i] = (double)o->omega[i];
        m->domega[i] = (double)o->domega[i];
        m->centre[i] = (double)o->centre[i];
    }
    double qn = 0;
    for (int i = 0; i < 4; ++i) qn += (double)o->quat[i] * (double)o->quat[i];
    qn = sqrt(qn);
    for (int i = 0; i < 4; ++i) m->quat[i] = qn > 0 ? (double)o->quat[i] / qn : (i == 0);
    m->gamma = (double)o->gamma;
    m->dgamma = (double)o->dgamma;
    m->ddgamma = (double)o->ddgamma;
    m->tilt = (double)o->tilt;
    m->eta_pmd = (double)o->eta_pmd;
    m->eta_pen = (double)o->eta_pen;
    m->n_containers = n->n_containers;
    m->eta_predicted[0] = m->eta_pmd;
    for (int k = 1; k < n->n_containers; ++k) m->eta_predicted[k] = n->extra[k].eta;
    m->flags = (int32_t)o->flags;
    m->setpoint_status = (int32_t)st;
    m->session_action = (int32_t)action;
}

static void start_law(slosh_ctrl_node *n);

/* One tick at n->next_tick: the queued setpoint of this tick if any (valid
 * frame), a plain tick when `framed` (the step itself is the frame), or a
 * tick without a frame (silence). */
static void run_tick(slosh_ctrl_node *n, int framed, slosh_ctrl_output_t *m)
{
    const int64_t tick = n->next_tick;
    if (n->law_path != NULL && tick == n->law_tick) start_law(n);
    const slosh_setpoint_t *queued = NULL;
    for (int i = 0; i < n->queued; ++i)
        if (n->queue[i].tick == tick) queued = &n->queue[i];
    slosh_link_frame frame;
    memset(&frame, 0, sizeof frame);
    frame.type = queued != NULL ? SLOSH_LINK_SETPOINT : SLOSH_LINK_TICK;
    const slosh_session_action action =
        slosh_session_link_take(&n->link, framed || queued != NULL ? &frame : NULL, queued != NULL);
    slosh_setpoint sp;
    if (queued != NULL) to_setpoint(queued, &sp);
    slosh_ctrl_output out;
    const slosh_status st = build_tick(n, action, queued != NULL ? &sp : NULL, &out);
    if (st < 0) ++n->setpoints_rejected;
    /* drop what this tick consumed or what is already in the past */
    int w = 0;
    for (int i = 0; i < n->queued; ++i)
        if (n->queue[i].tick > tick) n->queue[w++] = n->queue[i];
    n->queued = w;
    step_extra(n, &out);
    to_message(n, tick, &out, st, action, m);
    ++n->ticks;
    ++n->next_tick;
}

/* ---- a planned law -------------------------------------------------------- */

/* Reads the law file and builds the build's table (checked when it starts). */
static slosh_status load_law(slosh_ctrl_node *n)
{
    slosh_law_file f;
    char why[128];
    if (slosh_law_file_read(n->law_path, &f, why, sizeof why) != 0) {
        fprintf(stderr, "slosh-ctrl-node: %s: %s\n", n->law_path, why);
        return SLOSH_E_RANGE;
    }
    const size_t count = (size_t)f.n_seg + 1u;
    free(n->law_knots);
    n->law_knots = calloc(count, sizeof *n->law_knots);
    if (n->law_knots == NULL) {
        slosh_law_file_free(&f);
        return SLOSH_E_RANGE;
    }
    for (size_t k = 0; k < count; ++k)
        for (int i = 0; i < 4; ++i) {
            n->law_knots[k].p[i] = (slosh_real)f.knots[16 * k + (size_t)i];
            n->law_knots[k].v[i] = (slosh_real)f.knots[16 * k + 4 + (size_t)i];
            n->law_knots[k].a[i] = (slosh_real)f.knots[16 * k + 8 + (size_t)i];
            n->law_knots[k].d[i] = (slosh_real)f.knots[16 * k + 12 + (size_t)i];
        }
    n->law = (slosh_law){(slosh_real)f.dt, f.seg_sub, f.n_seg, n->law_knots};
    slosh_law_file_free(&f);
    slosh_status st;
#ifdef SLOSH_NODE_FIXED
    free(n->law_q31_knots);
    n->law_q31_knots = calloc(count, sizeof *n->law_q31_knots);
    if (n->law_q31_knots == NULL) return SLOSH_E_RANGE;
    if ((st = slosh_qdesign_law(&n->law, &n->qcfg, &n->cfg.lin, &n->cfg.rot, &n->law_q31, n->law_q31_knots, count)) !=
        SLOSH_OK)
        fprintf(stderr, "slosh-ctrl-node: the law does not fit the fixed formats: %s\n", slosh_status_str(st));
#else
    st = slosh_law_check(&n->law, NULL);
    if (st != SLOSH_OK) fprintf(stderr, "slosh-ctrl-node: the law table is refused: %s\n", slosh_status_str(st));
#endif
    return st;
}

/* Starts the loaded law before the tick at n->law_tick (at rest: the
 * controller refuses it otherwise, which is reported and counted). */
static void start_law(slosh_ctrl_node *n)
{
#ifdef SLOSH_NODE_FIXED
    const slosh_status st = slosh_ctrl_q31_play_law(&n->ctrl, &n->law_q31);
#else
    const slosh_status st = slosh_ctrl_play_law(&n->ctrl, &n->law);
#endif
    if (st != SLOSH_OK) {
        ++n->setpoints_rejected;
        fprintf(stderr, "slosh-ctrl-node: the controller refused the law at tick %lld: %s\n", (long long)n->next_tick,
                slosh_status_str(st));
    }
}

/* ---- configuration ------------------------------------------------------- */

static slosh_status configure(slosh_ctrl_node *n, const slosh_ctrl_config_t *m)
{
    slosh_ctrl_config *c = &n->cfg;
    slosh_container box = {(slosh_real)m->container.radius, (slosh_real)m->container.fill_height,
                           (slosh_real)m->container.density, (slosh_real)m->container.kinematic_viscosity,
                           (slosh_real)m->container.gravity};
    slosh_ctrl_config_default(c, &box);
    c->dt = (slosh_real)m->dt;
    for (int i = 0; i < 3; ++i) {
        c->workspace_min[i] = (slosh_real)m->workspace_min[i];
        c->workspace_max[i] = (slosh_real)m->workspace_max[i];
        c->initial_position[i] = (slosh_real)m->initial_position[i];
    }
    c->gamma_max = (slosh_real)m->gamma_max;
    c->tilt_max = (slosh_real)m->tilt_max;
    c->zero_mode_periods = m->zero_mode_periods;
    c->lin_order = m->lin_order;
    c->centre_at_pendulum = m->centre_at_pendulum;
    c->centre_height = (slosh_real)m->centre_height;
    c->rim_height = (slosh_real)m->rim_height;
    c->initial_gamma = (slosh_real)m->initial_gamma;
    c->lin = (slosh_limits){(slosh_real)m->lin.vel, (slosh_real)m->lin.acc, (slosh_real)m->lin.jerk,
                            (slosh_real)m->lin.snap};
    c->rot = (slosh_limits){(slosh_real)m->rot.vel, (slosh_real)m->rot.acc, (slosh_real)m->rot.jerk,
                            (slosh_real)m->rot.snap};
    slosh_status st;
#ifdef SLOSH_NODE_FIXED
    if ((st = slosh_qdesign_ctrl(c, NULL, NULL, &n->qcfg)) != SLOSH_OK) return st;
    if ((st = slosh_ctrl_q31_init(&n->ctrl, &n->qcfg)) != SLOSH_OK) return st;
#else
    if ((st = slosh_ctrl_init(&n->ctrl, c)) != SLOSH_OK) return st;
#endif
    n->dt = m->dt;
    n->n_containers = m->n_containers;
    slosh_params params;
    if ((st = slosh_params_compute(&c->container, 3, &params)) < 0) return st;
    const slosh_estimator_config pmd = {SLOSH_MODEL_PMD, SLOSH_HEIGHT_PMSD, 0, 1};
    slosh_excitation rest;
    slosh_excitation_rest(&rest, c->container.gravity);
    for (int k = 1; k < n->n_containers; ++k) {
        extra_container *x = &n->extra[k];
        double r2 = 0;
        for (int i = 0; i < 3; ++i) {
            x->offset[i] = m->container_offset[k][i];
            r2 += x->offset[i] * x->offset[i];
        }
        x->eta = 0;
#ifdef SLOSH_NODE_FIXED
        /* Bounds of the offset container's excitation: twice the limits (the
         * ceilings of the fixed tick), the centripetal and tangential terms. */
        const double r = sqrt(r2), w = 2.0 * m->rot.vel + 0.5, dw = 2.0 * m->rot.acc + 2.0;
        const slosh_qdesign_bounds b = {m->container.gravity + 2.0 * m->lin.acc + (w * w + dw) * r + 5.0, w, dw};
        slosh_estimator_q31_config qe;
        slosh_excitation_q31 qrest;
        if ((st = slosh_qdesign_estimator(&params, &pmd, m->dt, &b, &qe, &x->units)) != SLOSH_OK) return st;
        if ((st = slosh_qdesign_excitation(&x->units, &rest, &qrest)) != SLOSH_OK) return st;
        if ((st = slosh_estimator_q31_init(&x->est, &qe, &qrest)) != SLOSH_OK) return st;
#else
        (void)r2;
        if ((st = slosh_estimator_init(&x->est, &params, &pmd, c->dt, &rest)) != SLOSH_OK) return st;
#endif
    }
    if (n->law_path != NULL && (st = load_law(n)) != SLOSH_OK) return st;
    slosh_session_link_init(&n->link, (unsigned long)m->timeout_ticks);
    n->run_id = m->run_id;
    n->next_tick = 0;
    n->queued = 0;
    return SLOSH_OK;
}

/* ---- handlers ------------------------------------------------------------- */

static void on_config(const lcm_recv_buf_t *rbuf, const char *channel, const slosh_ctrl_config_t *m, void *user)
{
    (void)rbuf;
    slosh_ctrl_node *n = user;
    const char *why = slosh_msg_check_ctrl_config(m);
    if (why != NULL) {
        reject(n, channel, why);
        return;
    }
    if (n->state != SLOSH_NODE_HELLO) {
        if (m->run_id != n->run_id) reject(n, channel, "a configuration for another run");
        else publish_status(n, SLOSH_OK); /* a repeated configuration: confirm again */
        return;
    }
    const slosh_status st = configure(n, m);
    if (st != SLOSH_OK) {
        n->state = SLOSH_NODE_FAILED;
        n->run_id = m->run_id;
        fprintf(stderr, "slosh-ctrl-node: configuration refused: %s\n", slosh_status_str(st));
        publish_status(n, st);
        return;
    }
    n->state = SLOSH_NODE_READY;
    n->last_step = slosh_node_now();
    publish_status(n, SLOSH_OK);
}

static void on_setpoint(const lcm_recv_buf_t *rbuf, const char *channel, const slosh_setpoint_t *m, void *user)
{
    (void)rbuf;
    slosh_ctrl_node *n = user;
    if (n->state != SLOSH_NODE_READY) return;
    const char *why = slosh_msg_check_setpoint(m);
    if (why == NULL && m->tick < n->next_tick) why = "for a tick already run";
    if (why == NULL && !slosh_msg_time_consistent(m->utime, m->tick, n->dt)) why = "time does not match its tick";
    if (why == NULL && n->queued >= QUEUE_MAX) why = "too many setpoints waiting";
    if (why != NULL) {
        reject(n, channel, why);
        return;
    }
    for (int i = 0; i < n->queued; ++i)
        if (n->queue[i].tick == m->tick) {
            n->queue[i] = *m; /* the later one for the same tick wins */
            return;
        }
    n->queue[n->queued++] = *m;
}

static void on_step(const lcm_recv_buf_t *rbuf, const char *channel, const slosh_step_t *m, void *user)
{
    (void)rbuf;
    slosh_ctrl_node *n = user;
    if (n->state != SLOSH_NODE_READY) return;
    const char *why = slosh_msg_check_step(m);
    if (why == NULL && m->run_id != n->run_id) why = "another run";
    if (why == NULL && m->finish == 0 && m->tick != n->next_tick) why = "not the next tick (lost or repeated step)";
    if (why == NULL && !slosh_msg_time_consistent(m->utime, m->tick, n->dt)) why = "time does not match its tick";
    if (why != NULL) {
        reject(n, channel, why);
        return;
    }
    n->last_step = slosh_node_now();
    if (m->finish) {
        n->state = SLOSH_NODE_DONE;
        publish_status(n, SLOSH_OK);
        return;
    }
    if (m->count == 1) {
        slosh_ctrl_output_t out;
        run_tick(n, 1, &out);
        slosh_ctrl_output_t_publish(n->lcm, SLOSH_CH_OUTPUT, &out);
        return;
    }
    slosh_ctrl_output_batch_t *b = &n->batch;
    memset(b, 0, sizeof *b);
    b->tick = n->next_tick;
    b->utime = (int64_t)llround((double)b->tick * n->dt * 1e6);
    b->count = m->count;
    for (int i = 0; i < m->count; ++i) run_tick(n, 1, &b->out[i]);
    for (int i = m->count; i < SLOSH_MSG_MAX_BATCH; ++i) b->out[i].quat[0] = 1; /* unused entries stay valid */
    slosh_ctrl_output_batch_t_publish(n->lcm, SLOSH_CH_OUTPUT_BATCH, b);
}

/* ---- silence: the braked stop on the node's own clock --------------------- */

static void sleep_until(double t)
{
    struct timespec ts;
    const double now = slosh_node_now();
    if (t <= now) return;
    const double d = t - now;
    ts.tv_sec = (time_t)d;
    ts.tv_nsec = (long)((d - (double)ts.tv_sec) * 1e9);
    nanosleep(&ts, NULL);
}

static void brake_to_rest(slosh_ctrl_node *n)
{
    fprintf(stderr, "slosh-ctrl-node: no step for %.3f s after tick %lld: simulator lost, braking\n", n->silence_s,
            (long long)n->next_tick);
    double t = slosh_node_now();
    n->rest_ticks = 0;
    for (n->lost_ticks = 0; n->lost_ticks < LOST_TICKS_MAX; ++n->lost_ticks) {
        slosh_ctrl_output_t out;
        run_tick(n, 0, &out);
        slosh_ctrl_output_t_publish(n->lcm, SLOSH_CH_OUTPUT, &out);
        n->rest_ticks = (n->link.stopped && !(out.flags & 1)) ? n->rest_ticks + 1 : 0;
        if (n->rest_ticks >= REST_TICKS_AFTER_STOP) break;
        t += n->dt;
        sleep_until(t);
    }
    n->state = n->rest_ticks >= REST_TICKS_AFTER_STOP ? SLOSH_NODE_LOST : SLOSH_NODE_FAILED;
    fprintf(stderr, "slosh-ctrl-node: %s after %ld ticks on its own clock (%lu command timeouts)\n",
            n->state == SLOSH_NODE_LOST ? "at rest" : "not at rest", n->lost_ticks,
            (unsigned long)n->link.timeouts);
    publish_status(n, SLOSH_OK);
}

/* ---- life cycle ----------------------------------------------------------- */

slosh_ctrl_node *slosh_ctrl_node_create(lcm_t *lcm, double silence_s, const char *law_path, long long law_tick)
{
    if (lcm == NULL || !(silence_s > 0)) return NULL;
    slosh_ctrl_node *n = calloc(1, sizeof *n);
    if (n == NULL) return NULL;
    n->lcm = lcm;
    n->silence_s = silence_s;
    n->law_path = law_path;
    n->law_tick = law_tick;
    n->state = SLOSH_NODE_HELLO;
    n->dt = 1e-3;
    n->last_hello = -1e9;
    n->sub_config = slosh_ctrl_config_t_subscribe(lcm, SLOSH_CH_CONFIG, on_config, n);
    n->sub_setpoint = slosh_setpoint_t_subscribe(lcm, SLOSH_CH_SETPOINT, on_setpoint, n);
    n->sub_step = slosh_step_t_subscribe(lcm, SLOSH_CH_STEP, on_step, n);
    if (n->sub_config == NULL || n->sub_setpoint == NULL || n->sub_step == NULL) {
        slosh_ctrl_node_destroy(n);
        return NULL;
    }
    return n;
}

void slosh_ctrl_node_destroy(slosh_ctrl_node *n)
{
    if (n == NULL) return;
    if (n->sub_config) slosh_ctrl_config_t_unsubscribe(n->lcm, n->sub_config);
    if (n->sub_setpoint) slosh_setpoint_t_unsubscribe(n->lcm, n->sub_setpoint);
    if (n->sub_step) slosh_step_t_unsubscribe(n->lcm, n->sub_step);
    free(n->law_knots);
#ifdef SLOSH_NODE_FIXED
    free(n->law_q31_knots);
#endif
    free(n);
}

void slosh_ctrl_node_idle(slosh_ctrl_node *n, double now)
{
    if (n->state == SLOSH_NODE_HELLO && now - n->last_hello >= HELLO_PERIOD_S) {
        n->last_hello = now;
        publish_status(n, SLOSH_OK);
    }
    if (n->state == SLOSH_NODE_READY && now - n->last_step > n->silence_s) brake_to_rest(n);
}

int slosh_ctrl_node_state(const slosh_ctrl_node *n) { return n->state; }

void slosh_ctrl_node_counters(const slosh_ctrl_node *n, long long *ticks, long long *rejected,
                              long long *setpoints_rejected, long long *timeouts)
{
    if (ticks) *ticks = n->ticks;
    if (rejected) *rejected = n->rejected;
    if (setpoints_rejected) *setpoints_rejected = n->setpoints_rejected;
    if (timeouts) *timeouts = (long long)n->link.timeouts;
}
