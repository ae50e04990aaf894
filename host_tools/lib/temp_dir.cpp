// temp_dir.cpp - mkdtemp(3) folder with registered contents (see header).
#include "temp_dir.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "signal_cleanup.hpp"

namespace slosh {

TempDir::TempDir(const std::string &prefix)
{
    const char *env = std::getenv("TMPDIR");
    const std::string root = env && env[0] == '/' ? env : "/tmp";
    std::string tmpl = root + "/" + prefix + "XXXXXX";
    SignalsHeld held;  // created and registered, or neither
    if (!::mkdtemp(tmpl.data()))
        throw std::runtime_error("cannot create a temporary folder in " + root + ": " + std::strerror(errno));
    dir_ = tmpl;
    handles_.push_back(cleanup_folder(dir_));
}

std::string TempDir::file(const std::string &name)
{
    const std::string p = dir_ + "/" + name;
    files_.push_back(p);
    handles_.push_back(cleanup_file(p));
    return p;
}

TempDir::~TempDir()
{
    for (const auto &f : files_) ::unlink(f.c_str());
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);  // anything a child left there too
    for (int h : handles_) cleanup_forget(h);
}

}  // namespace slosh
