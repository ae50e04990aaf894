/* node_common.c - URLs, waiting and the clock of the simulation nodes (see header). */
#define _POSIX_C_SOURCE 200809L
#include "node_common.h"

#include <errno.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>

static void say(char *why, size_t n, const char *text)
{
    if (why != NULL && n > 0) snprintf(why, n, "%s", text);
}

int slosh_node_url_allowed(const char *url, char *why, size_t why_size)
{
    if (url == NULL || url[0] == '\0') {
        say(why, why_size, "no LCM URL (the default multicast URL is never used): give tcpq://127.0.0.1:PORT");
        return 0;
    }
    const char *tcpq = "tcpq://127.0.0.1:";
    if (strncmp(url, tcpq, strlen(tcpq)) == 0) {
        const char *p = url + strlen(tcpq);
        char *end = NULL;
        errno = 0;
        const long port = strtol(p, &end, 10);
        if (errno != 0 || end == p || *end != '\0' || port < 1 || port > 65535) {
            say(why, why_size, "tcpq URL needs a port 1..65535 and nothing after it");
            return 0;
        }
        return 1;
    }
    if (strcmp(url, "memq://") == 0) return 1;
    if (strncmp(url, "file://", 7) == 0 && url[7] != '\0') return 1;
    say(why, why_size, "only tcpq://127.0.0.1:PORT, memq:// and file://PATH are used (never multicast)");
    return 0;
}

lcm_t *slosh_node_lcm_create(const char *url, char *why, size_t why_size)
{
    if (!slosh_node_url_allowed(url, why, why_size)) return NULL;
    lcm_t *lcm = lcm_create(url);
    if (lcm == NULL) {
        say(why, why_size, "cannot connect (is the relay running?)");
        return NULL;
    }
    const int fd = lcm_get_fileno(lcm);
    if (fd >= 0 && strncmp(url, "tcpq://", 7) == 0) {
        const int one = 1;
        (void)setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    }
    return lcm;
}

int slosh_node_handle(lcm_t *lcm, double seconds)
{
    const int fd = lcm_get_fileno(lcm);
    if (fd < 0) return -1;
    struct pollfd p = {fd, POLLIN, 0};
    int ms = seconds <= 0 ? 0 : (int)(seconds * 1000.0 + 0.999);
    int r;
    do {
        r = poll(&p, 1, ms);
    } while (r < 0 && errno == EINTR);
    if (r < 0) return -1;
    if (r == 0) return 0;
    if (p.revents & (POLLERR | POLLNVAL)) return -1;
    if (lcm_handle(lcm) != 0) return -1;
    return 1;
}

double slosh_node_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
