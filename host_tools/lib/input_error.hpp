// input_error.hpp - the error a library function throws for bad input (a
// file, a name, a value the caller passed): the tool reports it with exit code 2.
#pragma once

#include <stdexcept>

namespace slosh {

struct InputError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace slosh
