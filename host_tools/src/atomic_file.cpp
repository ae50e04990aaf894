// atomic_file.cpp - temporary file plus rename(2).
#include "atomic_file.hpp"

#include <cstdio>
#include <unistd.h>

namespace slosh {

AtomicFile::AtomicFile(const std::string &path) : path_(path)
{
    tmp_ = path + ".tmp." + std::to_string(static_cast<long>(::getpid()));
    out_.open(tmp_, std::ios::binary | std::ios::trunc);
    if (!out_) throw OutputError(path + ": cannot create output file");
    out_.precision(10);
}

AtomicFile::~AtomicFile()
{
    if (!done_) {
        out_.close();
        std::remove(tmp_.c_str());
    }
}

void AtomicFile::commit()
{
    out_.flush();
    const bool ok = static_cast<bool>(out_);
    out_.close();
    if (!ok || std::rename(tmp_.c_str(), path_.c_str()) != 0) {
        std::remove(tmp_.c_str());
        done_ = true;
        throw OutputError(path_ + ": write failed");
    }
    done_ = true;
}

void write_file_atomic(const std::string &path, const std::string &text)
{
    AtomicFile f(path);
    f.stream() << text;
    f.commit();
}

}  // namespace slosh
