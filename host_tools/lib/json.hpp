// json.hpp - a small JSON reader (objects, arrays, strings, numbers, true,
// false, null) for the validation metadata, and string escaping for writers.
#pragma once

#include "input_error.hpp"

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace slosh {

struct JsonError : InputError {
    using InputError::InputError;
};

struct JsonValue {
    enum class Type { Null, Bool, Number, String, Array, Object } type = Type::Null;
    bool boolean = false;
    double number = 0;
    std::string string;
    std::vector<JsonValue> array;
    std::map<std::string, JsonValue> object;

    const JsonValue *find(const std::string &key) const;
    // Typed accessors that throw JsonError naming the key.
    double number_at(const std::string &key) const;
    std::string string_at(const std::string &key) const;
};

JsonValue parse_json(const std::string &text, const std::string &name);
std::string json_escape(const std::string &s);
// A JSON number with `digits` significant digits; JSON has no inf or nan, so
// a non-finite value is a JsonError naming `key` (nothing is written then).
std::string json_number(double v, const std::string &key, int digits = 10);

}  // namespace slosh
