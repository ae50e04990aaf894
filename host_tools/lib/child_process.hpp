// child_process.hpp - a child program the tool starts: its output to a log
// file, ended by its pid on every way out (destructor: SIGKILL and reap), and
// registered for the signal cleanup so that Ctrl-C leaves nothing behind.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace slosh {

class ChildProcess {
public:
    // Starts argv[0] (searched in PATH unless it has a slash) with standard
    // input from /dev/null and standard output and error to `log`; `env` adds
    // NAME=VALUE entries to the environment. Throws std::runtime_error naming
    // the program if it cannot be started.
    ChildProcess(const std::vector<std::string> &argv, const std::string &log,
                 const std::vector<std::string> &env = {});
    ~ChildProcess();
    ChildProcess(const ChildProcess &) = delete;
    ChildProcess &operator=(const ChildProcess &) = delete;

    pid_t pid() const { return pid_; }
    const std::string &name() const { return name_; }
    // True once the child has ended (reaped); exit_code() is then its code,
    // or 128 + the signal that ended it.
    bool poll();
    // Waits up to `seconds` for the end; true if it ended.
    bool wait(double seconds);
    // SIGTERM (and SIGCONT, for a stopped child), `grace` seconds, then SIGKILL; reaped.
    void stop(double grace = 2.0);
    int exit_code() const { return code_; }
    // The last `max_lines` lines of its log, for messages.
    std::string log_tail(int max_lines = 5) const;

private:
    std::string name_, log_;
    pid_t pid_ = -1;
    int handle_ = -1;
    int code_ = -1;
    bool ended_ = false;
};

}  // namespace slosh
