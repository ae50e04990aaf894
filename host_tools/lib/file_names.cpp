// file_names.cpp - the control-character check (see header).
#include "file_names.hpp"

#include <cstdio>

#include "input_error.hpp"
#include "text_escape.hpp"

namespace slosh {

void check_file_name(const std::string &what, const std::string &name)
{
    if (name.empty()) throw InputError(what + ": empty file name");
    for (size_t i = 0; i < name.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(name[i]);
        if (c < 0x20 || c == 0x7f) {
            char code[8];
            std::snprintf(code, sizeof code, "0x%02x", c);
            throw InputError(what + ": the file name '" + printable(name) + "' holds a control character (" +
                             code + " at byte " + std::to_string(i) + "); rename it");
        }
    }
}

}  // namespace slosh
