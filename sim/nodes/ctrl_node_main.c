/* ctrl_node_main.c - slosh-ctrl-node-{double,float,fixed}: the controller tick of one build as an LCM node. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ctrl_node.h"
#include "node_common.h"

static const char *kBuildName[] = {"double", "float", "fixed"};

static void usage(FILE *f, const char *prog)
{
    fprintf(f,
            "usage: %s --url tcpq://127.0.0.1:PORT [--law FILE [--law-tick N]] [--silence-ms MS] [--start-timeout-s S]\n"
            "\n"
            "The controller tick (%s build) behind LCM, driven in lockstep by slosh-arm-sim\n"
            "(started by `slosh sim`). It waits for a configuration, then runs one tick per\n"
            "step message and answers with its output. If the steps stop for MS of wall\n"
            "time (default 500) it brakes to rest on its own 1 kHz clock and exits 4.\n"
            "\n"
            "  --url URL            tcpq://127.0.0.1:PORT (LCM relay), memq:// or file://PATH;\n"
            "                       never the multicast default\n"
            "  --law FILE           a planned law's knot table (written by slosh sim --scenario law):\n"
            "                       the controller plays it from tick N (default 0; at rest)\n"
            "  --silence-ms MS      simulator silence that counts as lost (1..60000, default 500)\n"
            "  --start-timeout-s S  give up without a configuration after S s (default 30)\n"
            "\n"
            "exit: 0 run finished, 2 bad arguments, 3 configuration refused or start timeout,\n"
            "      4 simulator lost (braked to rest), 5 connection lost\n",
            prog, kBuildName[slosh_ctrl_node_build()]);
}

static int parse_number(const char *text, double lo, double hi, double *out)
{
    char *end = NULL;
    const double v = strtod(text, &end);
    if (end == text || *end != '\0' || !(v >= lo && v <= hi)) return 0;
    *out = v;
    return 1;
}

int main(int argc, char **argv)
{
    const char *url = NULL, *law = NULL;
    double silence_ms = 500, start_timeout = 30, law_tick = 0;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout, argv[0]);
            return 0;
        }
        if (i + 1 >= argc) {
            fprintf(stderr, "%s: %s needs a value (or is unknown); see --help\n", argv[0], a);
            return 2;
        }
        const char *v = argv[++i];
        if (strcmp(a, "--url") == 0) {
            url = v;
        } else if (strcmp(a, "--law") == 0) {
            law = v;
        } else if (strcmp(a, "--law-tick") == 0) {
            if (!parse_number(v, 0, 1e8, &law_tick) || law_tick != (double)(long long)law_tick) {
                fprintf(stderr, "%s: --law-tick must be an integer in 0..1e8\n", argv[0]);
                return 2;
            }
        } else if (strcmp(a, "--silence-ms") == 0) {
            if (!parse_number(v, 1, 60000, &silence_ms)) {
                fprintf(stderr, "%s: --silence-ms must be a number in 1..60000\n", argv[0]);
                return 2;
            }
        } else if (strcmp(a, "--start-timeout-s") == 0) {
            if (!parse_number(v, 0.1, 3600, &start_timeout)) {
                fprintf(stderr, "%s: --start-timeout-s must be a number in 0.1..3600\n", argv[0]);
                return 2;
            }
        } else {
            fprintf(stderr, "%s: unknown option %s; see --help\n", argv[0], a);
            return 2;
        }
    }
    char why[160];
    if (!slosh_node_url_allowed(url, why, sizeof why)) {
        fprintf(stderr, "%s: %s\n", argv[0], why);
        return 2;
    }
    lcm_t *lcm = slosh_node_lcm_create(url, why, sizeof why);
    if (lcm == NULL) {
        fprintf(stderr, "%s: %s: %s\n", argv[0], url, why);
        return 5;
    }
    slosh_ctrl_node *node = slosh_ctrl_node_create(lcm, silence_ms * 1e-3, law, (long long)law_tick);
    if (node == NULL) {
        fprintf(stderr, "%s: out of memory\n", argv[0]);
        lcm_destroy(lcm);
        return 5;
    }
    const double start = slosh_node_now();
    int code = 0;
    for (;;) {
        const int st = slosh_ctrl_node_state(node);
        if (st == SLOSH_NODE_DONE) break;
        if (st == SLOSH_NODE_FAILED) {
            code = 3;
            break;
        }
        if (st == SLOSH_NODE_LOST) {
            code = 4;
            break;
        }
        if (st == SLOSH_NODE_HELLO && slosh_node_now() - start > start_timeout) {
            fprintf(stderr, "%s: no configuration within %g s\n", argv[0], start_timeout);
            code = 3;
            break;
        }
        const int r = slosh_node_handle(lcm, 0.005);
        if (r < 0) {
            fprintf(stderr, "%s: connection to %s lost\n", argv[0], url);
            if (st == SLOSH_NODE_READY) slosh_ctrl_node_idle(node, 1e300); /* brakes to rest */
            code = 5;
            break;
        }
        slosh_ctrl_node_idle(node, slosh_node_now());
    }
    slosh_ctrl_node_destroy(node);
    lcm_destroy(lcm);
    return code;
}
