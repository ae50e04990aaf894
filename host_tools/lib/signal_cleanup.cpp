// signal_cleanup.cpp - registry of temporary paths and child processes, and
// the signal handler that removes them (see header).
#include "signal_cleanup.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <new>

extern char **environ;

namespace slosh {

namespace {

enum Kind { kFree, kFile, kFolder, kProcess };

struct Entry {
    Kind kind;
    pid_t pid;
    char *path;  // malloc'ed
};

// Changed only with the signals held, so the handler always sees a whole table.
Entry *volatile g_entries = nullptr;
volatile size_t g_count = 0;
size_t g_capacity = 0;
bool g_installed = false;
const int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

void on_signal(int sig)
{
    const size_t n = g_count;
    Entry *e = g_entries;
    for (size_t i = 0; i < n; ++i)
        if (e[i].kind == kProcess) ::kill(e[i].pid, SIGKILL);
    for (size_t i = n; i-- > 0;) {
        if (e[i].kind == kFile) ::unlink(e[i].path);
        if (e[i].kind == kFolder) ::rmdir(e[i].path);
    }
    // SA_RESETHAND restored the default action; the signal is held until the
    // handler returns, then ends the process as it would have without us.
    ::raise(sig);
}

void hold(sigset_t *old)
{
    sigset_t s;
    sigemptyset(&s);
    for (int sig : kSignals) sigaddset(&s, sig);
    ::sigprocmask(SIG_BLOCK, &s, old);
}

void install()
{
    if (g_installed) return;
    g_installed = true;
    for (int sig : kSignals) {
        struct sigaction old;
        if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // e.g. under nohup
        struct sigaction sa;
        std::memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        for (int other : kSignals) sigaddset(&sa.sa_mask, other);
        sa.sa_flags = SA_RESETHAND;
        ::sigaction(sig, &sa, nullptr);
    }
}

int add(Kind kind, pid_t pid, const std::string &path)
{
    char *copy = nullptr;
    if (kind == kFile || kind == kFolder) {
        copy = static_cast<char *>(std::malloc(path.size() + 1));
        if (!copy) throw std::bad_alloc();
        std::memcpy(copy, path.c_str(), path.size() + 1);
    }
    sigset_t old;
    hold(&old);
    install();
    if (g_count == g_capacity) {
        // Grow; handles index the table, so entries keep their places.
        const size_t cap = g_capacity ? 2 * g_capacity : 64;
        Entry *bigger = static_cast<Entry *>(std::malloc(cap * sizeof(Entry)));
        if (!bigger) {
            ::sigprocmask(SIG_SETMASK, &old, nullptr);
            std::free(copy);
            throw std::bad_alloc();
        }
        if (g_count) std::memcpy(bigger, g_entries, g_count * sizeof(Entry));
        Entry *previous = g_entries;
        g_entries = bigger;
        g_capacity = cap;
        std::free(previous);
    }
    const size_t i = g_count;
    g_entries[i] = Entry{kind, pid, copy};
    g_count = i + 1;
    ::sigprocmask(SIG_SETMASK, &old, nullptr);
    return static_cast<int>(i);
}

}  // namespace

int cleanup_file(const std::string &path) { return add(kFile, 0, path); }
int cleanup_folder(const std::string &path) { return add(kFolder, 0, path); }
int cleanup_process(pid_t pid) { return add(kProcess, pid, ""); }

void cleanup_forget(int handle)
{
    if (handle < 0) return;
    sigset_t old;
    hold(&old);
    const size_t i = static_cast<size_t>(handle);
    char *path = nullptr;
    if (i < g_count) {
        path = g_entries[i].path;
        g_entries[i] = Entry{kFree, 0, nullptr};
        // Drop free entries at the end so a long run does not grow the table.
        size_t n = g_count;
        while (n > 0 && g_entries[n - 1].kind == kFree) --n;
        g_count = n;
    }
    ::sigprocmask(SIG_SETMASK, &old, nullptr);
    std::free(path);
}

int spawn_tracked(pid_t *pid, int *handle, const char *file, const posix_spawn_file_actions_t *actions,
                  char *const argv[])
{
    SignalsHeld held;
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setsigmask(&attr, &held.previous());
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    const int rc = posix_spawnp(pid, file, actions, &attr, argv, environ);
    posix_spawnattr_destroy(&attr);
    *handle = rc == 0 ? cleanup_process(*pid) : -1;
    return rc;
}

SignalsHeld::SignalsHeld() { hold(&old_); }

SignalsHeld::~SignalsHeld() { ::sigprocmask(SIG_SETMASK, &old_, nullptr); }

}  // namespace slosh
