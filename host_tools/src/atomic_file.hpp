// atomic_file.hpp - write a file completely or not at all: the data go to a
// temporary file beside the target, renamed over it by commit(). An
// uncommitted AtomicFile removes its temporary file.
#pragma once

#include <fstream>
#include <stdexcept>
#include <string>

namespace slosh {

struct OutputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class AtomicFile {
public:
    explicit AtomicFile(const std::string &path);
    ~AtomicFile();
    AtomicFile(const AtomicFile &) = delete;
    AtomicFile &operator=(const AtomicFile &) = delete;
    std::ostream &stream() { return out_; }
    const std::string &temp_path() const { return tmp_; }
    void commit();  // throws OutputError

private:
    std::string path_, tmp_;
    std::ofstream out_;
    bool done_ = false;
};

// Writes the whole text atomically.
void write_file_atomic(const std::string &path, const std::string &text);

}  // namespace slosh
