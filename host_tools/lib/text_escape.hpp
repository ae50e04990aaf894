// text_escape.hpp - the one helper for echoing user input (file names,
// option values, CSV fields and column names) in messages: every byte outside
// printable ASCII 0x20..0x7e (control bytes, DEL, bytes >= 0x80) becomes \xNN,
// so a message is always a single line of plain text and no terminal escape
// sequence reaches the terminal. Idempotent (a backslash is left as it is).
#pragma once

#include <string>

namespace slosh {

inline std::string printable(const std::string &s)
{
    static const char kHex[] = "0123456789abcdef";
    std::string out;
    out.reserve(s.size());
    for (const char ch : s) {
        const unsigned char c = static_cast<unsigned char>(ch);
        if (c >= 0x20 && c <= 0x7e) {
            out += ch;
        } else {
            out += "\\x";
            out += kHex[c >> 4];
            out += kHex[c & 15];
        }
    }
    return out;
}

}  // namespace slosh
