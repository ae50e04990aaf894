// target_link.cpp - serial, TCP and FIFO transports to a controller image (see header).
#include "target_link.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "input_error.hpp"

namespace slosh {

namespace {

using Clock = std::chrono::steady_clock;

Clock::time_point after(double s)
{
    return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string err() { return std::strerror(errno); }

std::string seconds_text(double s)
{
    char b[32];
    std::snprintf(b, sizeof b, "%g s", s);
    return b;
}

void close_fd(int &fd)
{
    if (fd >= 0) ::close(fd);
    fd = -1;
}

class SerialLink : public TargetLink {
public:
    SerialLink(const std::string &dev, long baud) : dev_(dev), speed_(serial_speed(baud)), baud_(baud) { open(0); }
    ~SerialLink() override { close_fd(fd_); }
    int read_fd() const override { return fd_; }
    void close() override { close_fd(fd_); }
    void open(double timeout) override
    {
        const auto end = after(timeout);
        for (;;) {
            fd_ = ::open(dev_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
            if (fd_ >= 0) break;
            if (Clock::now() >= end) throw std::runtime_error("cannot open " + dev_ + ": " + err());
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        termios t;
        if (::tcgetattr(fd_, &t) != 0) {
            close_fd(fd_);
            throw InputError("--port " + dev_ + " is not a serial device (" + err() + ")");
        }
        ::cfmakeraw(&t);
        t.c_cflag |= CLOCAL | CREAD;
        t.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
        t.c_iflag &= ~(IXON | IXOFF | IXANY);
        t.c_cc[VMIN] = 0;
        t.c_cc[VTIME] = 0;
        if (::cfsetispeed(&t, speed_) != 0 || ::cfsetospeed(&t, speed_) != 0 || ::tcsetattr(fd_, TCSANOW, &t) != 0) {
            close_fd(fd_);
            throw std::runtime_error("cannot set " + dev_ + " to " + std::to_string(baud_) + " baud raw: " + err());
        }
        ::tcflush(fd_, TCIOFLUSH);
    }
    std::string describe() const override { return dev_ + " at " + std::to_string(baud_) + " baud"; }

private:
    std::string dev_;
    unsigned speed_;
    long baud_;
    int fd_ = -1;
};

class TcpLink : public TargetLink {
public:
    TcpLink(int port, double timeout) : port_(port) { open(timeout); }
    ~TcpLink() override { close_fd(fd_); }
    int read_fd() const override { return fd_; }
    void close() override { close_fd(fd_); }
    void open(double timeout) override
    {
        const auto end = after(timeout);
        for (;;) {
            fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
            if (fd_ < 0) throw std::runtime_error("socket: " + err());
            sockaddr_in a{};
            a.sin_family = AF_INET;
            a.sin_port = htons(static_cast<uint16_t>(port_));
            a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
            if (::connect(fd_, reinterpret_cast<sockaddr *>(&a), sizeof a) == 0) break;
            close_fd(fd_);
            if (Clock::now() >= end) throw std::runtime_error("cannot connect to 127.0.0.1:" + std::to_string(port_) + ": " + err());
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        int one = 1;
        ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
    }
    std::string describe() const override { return "tcp:127.0.0.1:" + std::to_string(port_); }

private:
    int port_;
    int fd_ = -1;
};

class FifoLink : public TargetLink {
public:
    FifoLink(const std::string &to, const std::string &from, double timeout, std::function<void()> check) : to_(to), from_(from)
    {
        set_wait_check(std::move(check));
        open(timeout);
    }
    ~FifoLink() override { close(); }
    int read_fd() const override { return in_; }
    void close() override
    {
        close_fd(out_);
        close_fd(in_);
    }
    void open(double timeout) override
    {
        // A non-blocking open of a FIFO's writing end fails (ENXIO) until its reader is there.
        close();
        const auto end = after(timeout);
        while ((out_ = ::open(to_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC)) < 0) {
            if (errno != ENXIO && errno != EINTR) throw std::runtime_error("cannot open " + to_ + ": " + err());
            check();
            if (Clock::now() >= end) throw std::runtime_error("the target did not open its link within " + seconds_text(timeout));
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        in_ = ::open(from_.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
        if (in_ < 0) {
            const std::string why = err();
            close();
            throw std::runtime_error("cannot open " + from_ + ": " + why);
        }
    }
    std::string describe() const override { return "fifos " + to_ + ", " + from_; }

protected:
    int write_fd() const override { return out_; }

private:
    std::string to_, from_;
    int out_ = -1, in_ = -1;
};

}  // namespace

TargetLink::~TargetLink() = default;

size_t TargetLink::read_some(uint8_t *buf, size_t capacity)
{
    const int fd = read_fd();
    if (fd < 0) throw std::runtime_error(describe() + ": read on a closed link");
    const ssize_t r = ::read(fd, buf, capacity);
    if (r > 0) return static_cast<size_t>(r);
    if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return 0;
    if (r == 0) throw std::runtime_error(describe() + ": the other end closed the link");
    throw std::runtime_error(describe() + ": read failed: " + err());
}

void TargetLink::write_all(const uint8_t *p, size_t n, double timeout)
{
    const auto end = after(timeout);
    while (n > 0) {
        const int fd = write_fd();
        if (fd < 0) throw std::runtime_error(describe() + ": write on a closed link");
        const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
        const ssize_t w2 = (w < 0 && errno == ENOTSOCK) ? ::write(fd, p, n) : w;
        if (w2 > 0) {
            p += w2;
            n -= static_cast<size_t>(w2);
            continue;
        }
        if (w2 < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
            throw std::runtime_error(describe() + ": write failed: " + err());
        check();
        if (Clock::now() >= end) throw std::runtime_error(describe() + ": the target takes no bytes");
        pollfd q{fd, POLLOUT, 0};
        ::poll(&q, 1, 5);
    }
}

void TargetLink::read_exact(uint8_t *p, size_t n, double timeout)
{
    const auto end = after(timeout);
    while (n > 0) {
        const int fd = read_fd();
        if (fd < 0) throw std::runtime_error(describe() + ": read on a closed link");
        pollfd q{fd, POLLIN, 0};
        if (::poll(&q, 1, 20) <= 0) {
            check();
            if (Clock::now() >= end) throw std::runtime_error("no answer from the target within " + seconds_text(timeout));
            continue;
        }
        size_t got = 0;
        try {
            got = read_some(p, n);
        } catch (const std::runtime_error &) {
            // The other end closed: give the process time to be seen ending, so its reason comes first.
            for (int i = 0; i < 50; ++i) {
                check();
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
            }
            throw;
        }
        p += got;
        n -= got;
    }
}

unsigned serial_speed(long baud)
{
    switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 500000: return B500000;
    case 576000: return B576000;
    case 921600: return B921600;
    case 1000000: return B1000000;
    case 1152000: return B1152000;
    case 1500000: return B1500000;
    case 2000000: return B2000000;
    case 2500000: return B2500000;
    case 3000000: return B3000000;
    case 3500000: return B3500000;
    case 4000000: return B4000000;
    default: return 0;
    }
}

std::unique_ptr<TargetLink> open_serial_link(const std::string &device, long baud)
{
    if (serial_speed(baud) == 0)
        throw InputError("--baud " + std::to_string(baud) + " is not a serial rate (9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600, 1000000 ... 4000000)");
    struct stat st;
    if (::stat(device.c_str(), &st) != 0) throw InputError("--port " + device + ": " + err());
    if (!S_ISCHR(st.st_mode)) throw InputError("--port " + device + " is not a character device");
    return std::make_unique<SerialLink>(device, baud);
}

std::unique_ptr<TargetLink> open_tcp_link(int port, double timeout) { return std::make_unique<TcpLink>(port, timeout); }

std::unique_ptr<TargetLink> open_fifo_link(const std::string &to_target, const std::string &from_target, double timeout,
                                           std::function<void()> check)
{
    return std::make_unique<FifoLink>(to_target, from_target, timeout, std::move(check));
}

}  // namespace slosh
