// child_process.cpp - children started, logged and always ended by pid (see header).
#include "child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <fstream>
#include <stdexcept>
#include <thread>

#include "signal_cleanup.hpp"

extern char **environ;

namespace slosh {

ChildProcess::ChildProcess(const std::vector<std::string> &argv, const std::string &log,
                           const std::vector<std::string> &env)
    : name_(argv.empty() ? std::string() : argv[0]), log_(log)
{
    if (argv.empty()) throw std::runtime_error("no program to start");
    std::vector<std::string> args = argv;
    std::vector<char *> cargv;
    for (auto &a : args) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    // The environment: ours plus `env` (set before the spawn, restored after).
    std::vector<std::pair<std::string, std::string>> saved;
    for (const std::string &e : env) {
        const size_t eq = e.find('=');
        if (eq == std::string::npos) continue;
        const std::string key = e.substr(0, eq);
        const char *old = ::getenv(key.c_str());
        saved.emplace_back(key, old ? std::string("=") + old : std::string());
        ::setenv(key.c_str(), e.c_str() + eq + 1, 1);
    }
    const int err = spawn_tracked(&pid_, &handle_, args[0].c_str(), &fa, cargv.data());
    for (const auto &s : saved) {
        if (s.second.empty()) ::unsetenv(s.first.c_str());
        else ::setenv(s.first.c_str(), s.second.c_str() + 1, 1);
    }
    posix_spawn_file_actions_destroy(&fa);
    if (err != 0) {
        pid_ = -1;
        throw std::runtime_error("cannot start " + name_ + ": " + std::strerror(err));
    }
}

ChildProcess::~ChildProcess()
{
    if (!ended_ && pid_ > 0) {
        ::kill(pid_, SIGKILL);
        int st;
        while (::waitpid(pid_, &st, 0) < 0 && errno == EINTR) {
        }
    }
    if (handle_ >= 0) cleanup_forget(handle_);
}

bool ChildProcess::poll()
{
    if (ended_) return true;
    int st = 0;
    const pid_t w = ::waitpid(pid_, &st, WNOHANG);
    if (w == 0 || (w < 0 && errno == EINTR)) return false;
    ended_ = true;
    code_ = w == pid_ && WIFEXITED(st) ? WEXITSTATUS(st) : w == pid_ && WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
    if (handle_ >= 0) cleanup_forget(handle_);
    handle_ = -1;
    return true;
}

bool ChildProcess::wait(double seconds)
{
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!poll()) {
        if (std::chrono::steady_clock::now() >= end) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return true;
}

void ChildProcess::stop(double grace)
{
    if (poll()) return;
    ::kill(pid_, SIGTERM);
    ::kill(pid_, SIGCONT);
    if (wait(grace)) return;
    ::kill(pid_, SIGKILL);
    wait(10.0);
}

std::string ChildProcess::log_tail(int max_lines) const
{
    std::ifstream f(log_);
    std::deque<std::string> lines;
    std::string line;
    while (std::getline(f, line)) {
        if (line.size() > 300) line.resize(300);
        lines.push_back(line);
        if (static_cast<int>(lines.size()) > max_lines) lines.pop_front();
    }
    std::string out;
    for (const auto &l : lines) out += (out.empty() ? "" : "\n") + l;
    return out;
}

}  // namespace slosh
