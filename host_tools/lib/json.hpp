// json.hpp - JSON for the slosh tool on nlohmann::json: input files (meta.json,
// golden files) whose errors name the file, and numbers JSON can hold.
#pragma once

#include "input_error.hpp"

#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace slosh {

struct JsonError : InputError {
    using InputError::InputError;
};

// Objects keep their keys in insertion order, so written files read as built.
using Json = nlohmann::ordered_json;

// The JSON document in `text` (the contents of file `name`). Malformed JSON,
// a duplicated key or a number beyond the double range is a JsonError that
// names `name`.
Json parse_json(const std::string &text, const std::string &name);
// Members of an object, typed; a JsonError naming the key otherwise.
double json_number_at(const Json &object, const std::string &key);
std::string json_string_at(const Json &object, const std::string &key);
// `v` rounded to `digits` significant digits, for writing; JSON has no inf or
// nan, so a non-finite value is a JsonError naming `key` (nothing is written then).
double json_number(double v, const std::string &key, int digits = 10);
// The document as text: two-space indentation and a final newline; bytes that
// are not UTF-8 (from file names) are written as U+FFFD.
std::string json_text(const Json &document);

}  // namespace slosh
