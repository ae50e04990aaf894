/*
 * relay_shim.c - LD_PRELOAD library for LCM's Java TCP relay (lcm.lcm.TCPService).
 *
 * Two changes to the relay's sockets, nothing else:
 *   accept/accept4  TCP_NODELAY on every accepted connection. The relay writes
 *                   each forwarded message in several small pieces; with Nagle's
 *                   algorithm on, a publish/reply round trip waits for delayed
 *                   ACKs (~45 ms, 22 round trips/s), with it off ~1 800/s.
 *                   Setting it on the clients alone does not help: the delay is
 *                   on the relay's side of each connection.
 *   bind            an IPv4 or IPv6 wildcard address is replaced by the loopback
 *                   address, so the relay listens on 127.0.0.1 only (it binds all
 *                   interfaces by itself).
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <string.h>
#include <sys/socket.h>

typedef int (*accept_fn)(int, struct sockaddr *, socklen_t *);
typedef int (*accept4_fn)(int, struct sockaddr *, socklen_t *, int);
typedef int (*bind_fn)(int, const struct sockaddr *, socklen_t);

static void no_delay(int fd)
{
    if (fd < 0) return;
    const int one = 1;
    (void)setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one); /* fails harmlessly on non-TCP sockets */
}

int accept(int fd, struct sockaddr *addr, socklen_t *len)
{
    static accept_fn real;
    if (real == NULL) real = (accept_fn)dlsym(RTLD_NEXT, "accept");
    const int c = real(fd, addr, len);
    no_delay(c);
    return c;
}

int accept4(int fd, struct sockaddr *addr, socklen_t *len, int flags)
{
    static accept4_fn real;
    if (real == NULL) real = (accept4_fn)dlsym(RTLD_NEXT, "accept4");
    const int c = real(fd, addr, len, flags);
    no_delay(c);
    return c;
}

int bind(int fd, const struct sockaddr *addr, socklen_t len)
{
    static bind_fn real;
    if (real == NULL) real = (bind_fn)dlsym(RTLD_NEXT, "bind");
    if (addr != NULL && addr->sa_family == AF_INET && len >= (socklen_t)sizeof(struct sockaddr_in)) {
        struct sockaddr_in a;
        memcpy(&a, addr, sizeof a);
        if (a.sin_addr.s_addr == htonl(INADDR_ANY)) {
            a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
            return real(fd, (const struct sockaddr *)&a, sizeof a);
        }
    } else if (addr != NULL && addr->sa_family == AF_INET6 && len >= (socklen_t)sizeof(struct sockaddr_in6)) {
        struct sockaddr_in6 a;
        memcpy(&a, addr, sizeof a);
        if (memcmp(&a.sin6_addr, &in6addr_any, sizeof a.sin6_addr) == 0) {
            a.sin6_addr = in6addr_loopback;
            return real(fd, (const struct sockaddr *)&a, sizeof a);
        }
    }
    return real(fd, addr, len);
}
