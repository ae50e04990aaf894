// json.cpp - recursive-descent JSON reader.
#include "json.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace slosh {
namespace {

class Parser {
public:
    Parser(const std::string &t, const std::string &n) : s_(t), name_(n) {}
    JsonValue document()
    {
        JsonValue v = value(0);
        ws();
        if (i_ != s_.size()) fail("trailing characters after the JSON value");
        return v;
    }

private:
    const std::string &s_;
    std::string name_;
    size_t i_ = 0;

    [[noreturn]] void fail(const std::string &what)
    {
        std::ostringstream os;
        os << name_ << ": JSON error at offset " << i_ << ": " << what;
        throw JsonError(os.str());
    }
    void ws()
    {
        while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\r' || s_[i_] == '\t')) ++i_;
    }
    bool lit(const char *w)
    {
        size_t n = 0;
        while (w[n]) ++n;
        if (s_.compare(i_, n, w) == 0) {
            i_ += n;
            return true;
        }
        return false;
    }
    JsonValue value(int depth)
    {
        if (depth > 64) fail("nesting too deep");
        ws();
        if (i_ >= s_.size()) fail("unexpected end of input");
        JsonValue v;
        const char c = s_[i_];
        if (c == '{') {
            v.type = JsonValue::Type::Object;
            ++i_;
            ws();
            if (i_ < s_.size() && s_[i_] == '}') {
                ++i_;
                return v;
            }
            for (;;) {
                ws();
                if (i_ >= s_.size() || s_[i_] != '"') fail("expected a string key");
                std::string k = str();
                ws();
                if (i_ >= s_.size() || s_[i_] != ':') fail("expected ':'");
                ++i_;
                if (v.object.count(k)) fail("duplicated key '" + k + "'");
                v.object[k] = value(depth + 1);
                ws();
                if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
                if (i_ < s_.size() && s_[i_] == '}') { ++i_; return v; }
                fail("expected ',' or '}'");
            }
        }
        if (c == '[') {
            v.type = JsonValue::Type::Array;
            ++i_;
            ws();
            if (i_ < s_.size() && s_[i_] == ']') {
                ++i_;
                return v;
            }
            for (;;) {
                v.array.push_back(value(depth + 1));
                ws();
                if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
                if (i_ < s_.size() && s_[i_] == ']') { ++i_; return v; }
                fail("expected ',' or ']'");
            }
        }
        if (c == '"') {
            v.type = JsonValue::Type::String;
            v.string = str();
            return v;
        }
        if (lit("true")) { v.type = JsonValue::Type::Bool; v.boolean = true; return v; }
        if (lit("false")) { v.type = JsonValue::Type::Bool; return v; }
        if (lit("null")) return v;
        const char *b = s_.c_str() + i_;
        char *e = nullptr;
        const double d = std::strtod(b, &e);
        if (e == b || !std::isfinite(d)) fail("invalid value");
        i_ += static_cast<size_t>(e - b);
        v.type = JsonValue::Type::Number;
        v.number = d;
        return v;
    }
    std::string str()
    {
        ++i_;  // opening quote
        std::string out;
        while (i_ < s_.size() && s_[i_] != '"') {
            char c = s_[i_++];
            if (c == '\\') {
                if (i_ >= s_.size()) fail("unterminated escape");
                const char e = s_[i_++];
                switch (e) {
                case 'n': out += '\n'; break;
                case 't': out += '\t'; break;
                case 'r': out += '\r'; break;
                case 'b': out += '\b'; break;
                case 'f': out += '\f'; break;
                case 'u': {
                    if (i_ + 4 > s_.size()) fail("short \\u escape");
                    const unsigned long cp = std::strtoul(s_.substr(i_, 4).c_str(), nullptr, 16);
                    i_ += 4;
                    out += cp < 0x80 ? static_cast<char>(cp) : '?';
                    break;
                }
                default: out += e;
                }
            } else {
                out += c;
            }
        }
        if (i_ >= s_.size()) fail("unterminated string");
        ++i_;
        return out;
    }
};

}  // namespace

const JsonValue *JsonValue::find(const std::string &key) const
{
    auto it = object.find(key);
    return it == object.end() ? nullptr : &it->second;
}

double JsonValue::number_at(const std::string &key) const
{
    const JsonValue *v = find(key);
    if (!v || v->type != Type::Number) throw JsonError("missing or non-numeric key '" + key + "'");
    return v->number;
}

std::string JsonValue::string_at(const std::string &key) const
{
    const JsonValue *v = find(key);
    if (!v || v->type != Type::String) throw JsonError("missing or non-string key '" + key + "'");
    return v->string;
}

JsonValue parse_json(const std::string &text, const std::string &name) { return Parser(text, name).document(); }

std::string json_escape(const std::string &s)
{
    std::string out;
    for (char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
            } else {
                out += c;
            }
        }
    }
    return out;
}

std::string json_number(double v, const std::string &key, int digits)
{
    if (!std::isfinite(v)) {
        std::ostringstream os;
        os << "'" << json_escape(key) << "' is " << v << ", which JSON cannot hold (the inputs are beyond the range "
           << "the formulas can represent)";
        throw JsonError(os.str());
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    return buf;
}

}  // namespace slosh
