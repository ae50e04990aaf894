// atomic_file.cpp - staged outputs renamed into place together (see header).
#include "atomic_file.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>

#include "input_error.hpp"
#include "file_names.hpp"
#include "signal_cleanup.hpp"

namespace slosh {

namespace fs = std::filesystem;

struct OutputTransaction::Staged {
    std::string what, path;    // as given
    std::string target, tmp;   // real folder + name, and the temporary file beside it
    bool existed = false;
    dev_t dev = 0;
    ino_t ino = 0;
    std::ofstream out;
    int handle = -1;
    bool renamed = false;
};

namespace {

std::string err(int e) { return std::strerror(e); }

}  // namespace

OutputTransaction::OutputTransaction() = default;

OutputTransaction::~OutputTransaction()
{
    if (done_) return;
    for (auto &s : staged_) {
        s->out.close();
        if (!s->renamed) ::unlink(s->tmp.c_str());
        cleanup_forget(s->handle);
    }
    for (auto it = folders_.rbegin(); it != folders_.rend(); ++it) {
        ::rmdir(it->first.c_str());  // only if still empty
        cleanup_forget(it->second);
    }
}

void OutputTransaction::input(const std::string &path)
{
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) return;  // the reader reports it
    for (const auto &s : staged_)
        if (s->existed && s->dev == st.st_dev && s->ino == st.st_ino)
            throw InputError(s->what + ": " + s->path + " is the input " + path + "; choose another output file");
    inputs_.push_back({st.st_dev, st.st_ino, path});
}

void OutputTransaction::folder(const std::string &what, const std::string &dir)
{
    check_file_name(what, dir);
    std::vector<std::string> missing;
    fs::path p = fs::path(dir).lexically_normal();
    struct stat st;
    while (!p.empty() && ::stat(p.c_str(), &st) != 0) {
        if (errno != ENOENT) throw InputError(what + ": " + p.string() + ": " + err(errno));
        missing.push_back(p.string());
        const fs::path up = p.parent_path();
        if (up == p) break;
        p = up;
    }
    if (missing.empty() && !S_ISDIR(st.st_mode)) throw InputError(what + ": " + dir + " is not a folder");
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
        SignalsHeld held;  // created and registered, or neither
        if (::mkdir(it->c_str(), 0777) != 0) {
            if (errno == EEXIST && ::stat(it->c_str(), &st) == 0 && S_ISDIR(st.st_mode)) continue;
            throw InputError(what + ": cannot create " + *it + ": " + err(errno));
        }
        folders_.emplace_back(*it, cleanup_folder(*it));
    }
}

OutputTransaction::Staged &OutputTransaction::stage(const std::string &what, const std::string &path)
{
    check_file_name(what, path);
    auto s = std::make_unique<Staged>();
    s->what = what;
    s->path = path;
    struct stat st;
    if (::lstat(path.c_str(), &st) == 0) {
        if (S_ISLNK(st.st_mode))
            throw InputError(what + ": " + path + " is a symbolic link; outputs are never written through links "
                                                  "(give the file it points to)");
        if (S_ISDIR(st.st_mode)) throw InputError(what + ": " + path + " is a folder, not a file");
        if (!S_ISREG(st.st_mode)) throw InputError(what + ": " + path + " is not a regular file");
        s->existed = true;
        s->dev = st.st_dev;
        s->ino = st.st_ino;
        for (const auto &in : inputs_)
            if (in.dev == st.st_dev && in.ino == st.st_ino)
                throw InputError(what + ": " + path + " is the input " + in.path + "; choose another output file");
    } else if (errno != ENOENT) {
        throw InputError(what + ": " + path + ": " + err(errno));
    }
    const fs::path p(path);
    const std::string name = p.filename().string();
    if (name.empty() || name == "." || name == "..") throw InputError(what + ": " + path + " is a folder, not a file");
    const std::string dir = p.has_parent_path() ? p.parent_path().string() : ".";
    char real[PATH_MAX];
    if (!::realpath(dir.c_str(), real) || ::stat(real, &st) != 0 || !S_ISDIR(st.st_mode))
        throw InputError(what + ": no folder " + dir + " for " + path);
    s->target = std::string(real) + (std::strcmp(real, "/") ? "/" : "") + name;
    for (const auto &o : staged_)
        if (o->target == s->target || (s->existed && o->existed && o->dev == s->dev && o->ino == s->ino))
            throw InputError(what + ": " + path + " is also the output of " + o->what);
    std::string tmpl = std::string(real) + "/.slosh-XXXXXX";
    int fd;
    {
        SignalsHeld held;  // created and registered, or neither
        fd = ::mkstemp(tmpl.data());
        if (fd < 0) throw InputError(what + ": cannot write in " + dir + ": " + err(errno));
        s->tmp = tmpl;
        s->handle = cleanup_file(s->tmp);
    }
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    ::close(fd);
    s->out.open(s->tmp, std::ios::binary | std::ios::trunc);
    s->out.precision(10);
    staged_.push_back(std::move(s));
    if (!staged_.back()->out) throw OutputError(what + ": " + path + ": cannot open a temporary file");
    return *staged_.back();
}

std::ostream &OutputTransaction::stream(const std::string &what, const std::string &path)
{
    return stage(what, path).out;
}

std::string OutputTransaction::file(const std::string &what, const std::string &path)
{
    Staged &s = stage(what, path);
    s.out.close();  // the writer opens it by name
    return s.tmp;
}

void OutputTransaction::commit()
{
    for (auto &s : staged_) {
        if (s->out.is_open()) {
            s->out.flush();
            const bool ok = static_cast<bool>(s->out);
            s->out.close();
            if (!ok) throw OutputError(s->path + ": write failed");
        }
    }
    SignalsHeld held;  // all renamed, or (signal before this point) none
    std::string written;
    for (auto &s : staged_) {
        if (std::rename(s->tmp.c_str(), s->target.c_str()) != 0) {
            const int e = errno;
            throw OutputError(s->path + ": cannot rename into place: " + err(e) +
                              (written.empty() ? "" : "; already written:" + written));
        }
        s->renamed = true;
        written += " " + s->path;
    }
    for (auto &s : staged_) cleanup_forget(s->handle);
    for (auto &f : folders_) cleanup_forget(f.second);
    done_ = true;
}

AtomicFile::AtomicFile(const std::string &path, const std::string &what) : out_(txn_.stream(what, path)) {}

void write_file_atomic(const std::string &path, const std::string &text)
{
    AtomicFile f(path);
    f.stream() << text;
    f.commit();
}

}  // namespace slosh
