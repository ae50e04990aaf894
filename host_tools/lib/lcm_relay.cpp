// lcm_relay.cpp - the LCM TCP relay on a free loopback port (see header).
#include "lcm_relay.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace slosh {

namespace {

sockaddr_in loopback(int port)
{
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    return a;
}


bool accepts(int port)
{
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return false;
    sockaddr_in a = loopback(port);
    const bool ok = ::connect(fd, reinterpret_cast<sockaddr *>(&a), sizeof a) == 0;
    ::close(fd);
    return ok;
}

}  // namespace

int free_loopback_port()
{
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) throw std::runtime_error("no socket");
    sockaddr_in a = loopback(0);
    socklen_t n = sizeof a;
    if (::bind(fd, reinterpret_cast<sockaddr *>(&a), sizeof a) != 0 ||
        ::getsockname(fd, reinterpret_cast<sockaddr *>(&a), &n) != 0) {
        ::close(fd);
        throw std::runtime_error("no free loopback port (is the loopback interface up?)");
    }
    ::close(fd);
    return ntohs(a.sin_port);
}

LcmRelay::LcmRelay(const std::string &shim, const std::string &log, double timeout)
{
    if (::access(kLcmJar, R_OK) != 0)
        throw std::runtime_error(std::string("lcm relay: ") + kLcmJar + " missing (install liblcm-java; scripts/setup.sh does)");
    port_ = free_loopback_port();
    std::vector<std::string> env;
    if (!shim.empty()) env.push_back("LD_PRELOAD=" + shim);
    proc_ = std::make_unique<ChildProcess>(
        std::vector<std::string>{"java", "-Djava.net.preferIPv4Stack=true", "-Xss512k", "-cp", kLcmJar,
                                 "lcm.lcm.TCPService", std::to_string(port_)},
        log, env);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    while (!accepts(port_)) {
        if (proc_->poll())
            throw std::runtime_error("lcm relay: java exited with code " + std::to_string(proc_->exit_code()) + ": " +
                                     proc_->log_tail(2));
        if (std::chrono::steady_clock::now() > end) throw std::runtime_error("lcm relay: not accepting connections");
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

LcmRelay::~LcmRelay()
{
    if (proc_) proc_->stop(1.0);
}

}  // namespace slosh
