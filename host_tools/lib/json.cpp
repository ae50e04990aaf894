// json.cpp - the slosh tool's use of nlohmann::json (see header).
#include "json.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <vector>

namespace slosh {

Json parse_json(const std::string &text, const std::string &name)
{
    // Keys seen in each open object, innermost last: a repeated key would
    // otherwise silently replace the first.
    std::vector<std::set<std::string>> keys;
    const Json::parser_callback_t check = [&](int, Json::parse_event_t event, Json &parsed) {
        switch (event) {
        case Json::parse_event_t::object_start: keys.emplace_back(); break;
        case Json::parse_event_t::object_end: keys.pop_back(); break;
        case Json::parse_event_t::key:
            if (!keys.back().insert(parsed.get<std::string>()).second)
                throw JsonError(name + ": JSON error: duplicated key '" + parsed.get<std::string>() + "'");
            break;
        case Json::parse_event_t::value:
            if (parsed.is_number_float() && !std::isfinite(parsed.get<double>()))
                throw JsonError(name + ": JSON error: a number beyond the double range");
            break;
        default: break;
        }
        return true;
    };
    try {
        return Json::parse(text, check);
    } catch (const Json::exception &e) {
        // "[json.exception.parse_error.101] parse error at line 1, column 7: ..." without the tag.
        std::string what = e.what();
        const size_t tag = what.find("] ");
        if (what.compare(0, 1, "[") == 0 && tag != std::string::npos) what = what.substr(tag + 2);
        throw JsonError(name + ": JSON error: " + what);
    }
}

double json_number_at(const Json &object, const std::string &key)
{
    const auto it = object.is_object() ? object.find(key) : object.end();
    if (it == object.end() || !it->is_number()) throw JsonError("missing or non-numeric key '" + key + "'");
    return it->get<double>();
}

std::string json_string_at(const Json &object, const std::string &key)
{
    const auto it = object.is_object() ? object.find(key) : object.end();
    if (it == object.end() || !it->is_string()) throw JsonError("missing or non-string key '" + key + "'");
    return it->get<std::string>();
}

double json_number(double v, const std::string &key, int digits)
{
    if (!std::isfinite(v)) {
        std::ostringstream os;
        os << "'" << key << "' is " << v << ", which JSON cannot hold (the inputs are beyond the range "
           << "the formulas can represent)";
        throw JsonError(os.str());
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return std::strtod(buf, nullptr);
}

std::string json_text(const Json &document)
{
    return document.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

}  // namespace slosh
