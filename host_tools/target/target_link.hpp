// target_link.hpp - the byte transports to a controller image behind one
// interface: a serial device (a real board: termios raw mode, 8N1, no flow
// control, the given baud), QEMU's TCP serial port (-serial tcp:...,server=on)
// and the pair of semihosting FIFOs of the lockstep PIL (pil_bridge). Every
// transport is non-blocking underneath: reads and writes wait with poll and a
// deadline, and a closed link can be opened again (a cut cable, a restarted host).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace slosh {

class TargetLink {
public:
    virtual ~TargetLink();
    // The descriptor to poll for input (-1 while closed).
    virtual int read_fd() const = 0;
    // Reads what is there without waiting (0: nothing); throws std::runtime_error when the link broke.
    virtual size_t read_some(uint8_t *buf, size_t capacity);
    // Writes all n bytes within `timeout` seconds; throws std::runtime_error otherwise.
    virtual void write_all(const uint8_t *p, size_t n, double timeout);
    // Reads exactly n bytes within `timeout` seconds; throws std::runtime_error
    // when they do not come or the link broke.
    void read_exact(uint8_t *p, size_t n, double timeout);
    // A check the link's waits call every few milliseconds (e.g. "the target's
    // process still runs"); what it throws ends the wait. Also called before a
    // broken link is reported, so that its reason (the process ended) comes first.
    void set_wait_check(std::function<void()> check) { check_ = std::move(check); }
    virtual void close() = 0;
    // Opens the link again (after close); throws std::runtime_error when it cannot within `timeout` s.
    virtual void open(double timeout) = 0;
    bool is_open() const { return read_fd() >= 0; }
    virtual std::string describe() const = 0;

protected:
    virtual int write_fd() const { return read_fd(); }
    void check() const
    {
        if (check_) check_();
    }

private:
    std::function<void()> check_;
};

// The termios speed of a baud rate, or 0 when the rate is not one the kernel
// offers (9600 ... 4000000).
unsigned serial_speed(long baud);

// A serial device in raw mode. Throws InputError (exit 2) for a rate serial_speed refuses,
// std::runtime_error when the device cannot be opened or configured (also InputError when
// it does not exist or is not a terminal).
std::unique_ptr<TargetLink> open_serial_link(const std::string &device, long baud);

// A TCP connection to 127.0.0.1:port (QEMU's serial server), TCP_NODELAY on;
// retries until `timeout` seconds have passed.
std::unique_ptr<TargetLink> open_tcp_link(int port, double timeout);

// The PIL image's FIFOs: `to_target` written, `from_target` read, opened in
// the image's order. The writing end opens once the target has opened it for
// reading: retried until `timeout` s, calling `check` between tries (its
// exception ends the wait; it becomes the link's wait check).
std::unique_ptr<TargetLink> open_fifo_link(const std::string &to_target, const std::string &from_target, double timeout = 0,
                                           std::function<void()> check = {});

}  // namespace slosh
