// temp_dir.hpp - a private temporary folder (mode 0700, under $TMPDIR or
// /tmp) for files handed to other programs under fixed names. It and the
// files named through it are removed when it goes out of scope, and by the
// signal handler of signal_cleanup.hpp.
#pragma once

#include <string>
#include <vector>

namespace slosh {

class TempDir {
public:
    explicit TempDir(const std::string &prefix);  // throws std::runtime_error
    ~TempDir();
    TempDir(const TempDir &) = delete;
    TempDir &operator=(const TempDir &) = delete;
    const std::string &path() const { return dir_; }
    // dir/name, registered for removal (name: a fixed, plain name).
    std::string file(const std::string &name);

private:
    std::string dir_;
    std::vector<std::string> files_;
    std::vector<int> handles_;
};

}  // namespace slosh
