// atomic_file.hpp - the output files of one command, written completely and
// together, or not at all.
//
// An OutputTransaction stages every output as a temporary file with a short
// name (.slosh-XXXXXX) in the target's folder; commit() renames them all into
// place with SIGINT/SIGTERM/SIGHUP held, so a signal lands before (nothing
// written) or after (everything written). An uncommitted transaction, an
// error or one of those signals removes every staged file and every folder
// the transaction created. Staging refuses (InputError, exit code 2) an
// output that is a symbolic link (the tool never writes through a link), not
// a regular file, the same file as an input (after links, ".." and hard
// links) or as another output of the command, or in a missing folder.
#pragma once

#include <sys/types.h>

#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace slosh {

struct OutputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

class OutputTransaction {
public:
    OutputTransaction();
    ~OutputTransaction();  // without commit(): rolls back
    OutputTransaction(const OutputTransaction &) = delete;
    OutputTransaction &operator=(const OutputTransaction &) = delete;

    // A file the command reads: no output may be it.
    void input(const std::string &path);
    // Creates `dir` and missing parents (removed again on rollback if still empty).
    void folder(const std::string &what, const std::string &dir);
    // Stages the output `path` (`what` names it in messages, e.g. "--out") and
    // returns the stream of its temporary file.
    std::ostream &stream(const std::string &what, const std::string &path);
    // The same for writers that take a file name: the temporary file's path.
    std::string file(const std::string &what, const std::string &path);
    void commit();  // throws OutputError

private:
    struct Staged;
    struct Id {
        dev_t dev;
        ino_t ino;
        std::string path;
    };
    Staged &stage(const std::string &what, const std::string &path);
    std::vector<std::unique_ptr<Staged>> staged_;
    std::vector<Id> inputs_;
    std::vector<std::pair<std::string, int>> folders_;  // created by us, with cleanup handles
    bool done_ = false;
};

// One output file on its own.
class AtomicFile {
public:
    explicit AtomicFile(const std::string &path, const std::string &what = "output");
    std::ostream &stream() { return out_; }
    void commit() { txn_.commit(); }

private:
    OutputTransaction txn_;
    std::ostream &out_;
};

// Writes the whole text atomically.
void write_file_atomic(const std::string &path, const std::string &text);

}  // namespace slosh
