// lcm_relay.hpp - LCM's TCP relay (java lcm.lcm.TCPService from Debian's
// liblcm-java) as a child of the tool, on a free loopback port, with the
// project's socket shim preloaded (no Nagle delay, loopback only). The nodes
// then talk over tcpq://127.0.0.1:PORT. Multi-process tests run it inside
// `unshare -n` as well.
#pragma once

#include <memory>
#include <string>

#include "child_process.hpp"

namespace slosh {

// A TCP port the kernel just gave out on 127.0.0.1, closed again for the
// caller's server to bind (the relay's, QEMU's serial port); throws
// std::runtime_error when there is none.
int free_loopback_port();

class LcmRelay {
public:
    // Starts the relay (log: its output) and waits until it accepts
    // connections. `shim`: path of libslosh_relay_shim.so (empty: none, the
    // relay's default sockets). Throws std::runtime_error if java or lcm.jar is
    // missing or the relay does not come up within `timeout` seconds.
    LcmRelay(const std::string &shim, const std::string &log, double timeout = 20.0);
    ~LcmRelay();
    std::string url() const { return "tcpq://127.0.0.1:" + std::to_string(port_); }
    int port() const { return port_; }
    pid_t pid() const { return proc_->pid(); }

private:
    int port_ = 0;
    std::unique_ptr<ChildProcess> proc_;
};

// The jar of Debian's liblcm-java.
constexpr const char *kLcmJar = "/usr/share/java/lcm.jar";

}  // namespace slosh
