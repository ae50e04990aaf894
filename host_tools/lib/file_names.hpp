// file_names.hpp - file and folder names the tool accepts: no control
// characters (a newline or escape in a name would reach messages, plot
// scripts and terminals as commands).
#pragma once

#include <string>

namespace slosh {

// Throws InputError naming `what` (e.g. "--out") if the name is empty or
// holds a control character (bytes 0x01-0x1f and 0x7f).
void check_file_name(const std::string &what, const std::string &name);

}  // namespace slosh
