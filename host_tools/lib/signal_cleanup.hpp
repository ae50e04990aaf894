// signal_cleanup.hpp - what SIGINT, SIGTERM or SIGHUP must not leave behind.
// Registered child processes are killed, then registered temporary files
// unlinked and folders removed (latest first), with async-signal-safe calls
// only; then the signal takes its default action. Normal exits and errors
// clean up through destructors, which also forget their entries.
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/types.h>

#include <string>

namespace slosh {

// Each returns a handle for cleanup_forget().
int cleanup_file(const std::string &path);
int cleanup_folder(const std::string &path);
int cleanup_process(pid_t pid);
void cleanup_forget(int handle);

// posix_spawnp(3) of a child registered with cleanup_process() before any of
// those signals can be handled (the child starts with the caller's signal
// mask). Returns posix_spawnp's error code, 0 on success; *handle is for
// cleanup_forget() once the child has been reaped.
int spawn_tracked(pid_t *pid, int *handle, const char *file, const posix_spawn_file_actions_t *actions,
                  char *const argv[]);

// Holds SIGINT, SIGTERM and SIGHUP back while in scope (e.g. while a set of
// outputs is renamed into place, so that it lands whole or not at all).
class SignalsHeld {
public:
    SignalsHeld();
    ~SignalsHeld();
    SignalsHeld(const SignalsHeld &) = delete;
    SignalsHeld &operator=(const SignalsHeld &) = delete;
    const sigset_t &previous() const { return old_; }

private:
    sigset_t old_;
};

}  // namespace slosh
