#include "base/json_reader.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "base/error.h"
#include "base/files.h"

namespace turf {

using nlohmann::json;

JsonReader::JsonReader(const json& j, std::string file, std::string path)
    : j_(j), file_(std::move(file)), path_(std::move(path)) {
    if (j_.is_null()) j_ = json::object();
    if (!j_.is_object())
        throw InputError(file_, path_.empty() ? "(top level)" : path_, "must be a JSON object");
}

bool JsonReader::has(const std::string& key) const {
    return j_.contains(key);
}

const json* JsonReader::lookup(const std::string& key) {
    read_.insert(key);
    auto it = j_.find(key);
    return it == j_.end() ? nullptr : &*it;
}

const json* JsonReader::raw(const std::string& key) {
    return lookup(key);
}

void JsonReader::fail(const std::string& key, const std::string& what) const {
    throw InputError(file_, field(key), what);
}

// A required key that is absent: a key of this object that nothing read and
// that is spelled nearly like it is most likely the typo ("positon").
void JsonReader::failMissing(const std::string& key) const {
    std::vector<std::string> unread;
    for (auto it = j_.begin(); it != j_.end(); ++it)
        if (!read_.count(it.key())) unread.push_back(it.key());
    const std::string near = nearestWord(key, unread);
    fail(key, near.empty() ? "missing" : "missing (found \"" + near + "\": did you mean \"" + key + "\"?)");
}

namespace {

std::string rangeText(double lo, double hi) {
    std::ostringstream s;
    s << "[" << lo << ", " << hi << "]";
    return s.str();
}

std::string numberText(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
}

// What a JSON value is, for "must be X, found Y".
std::string foundText(const json& v) {
    switch (v.type()) {
        case json::value_t::string:
            return "a string";
        case json::value_t::boolean:
            return "a boolean";
        case json::value_t::null:
            return "null";
        case json::value_t::array:
            return "an array";
        case json::value_t::object:
            return "an object";
        default:
            return "a " + std::string(v.type_name());
    }
}

[[noreturn]] void failAt(const std::string& file, const std::string& field, const std::string& what) {
    throw InputError(file, field, what);
}

}  // namespace

double checkedNumber(const json& v, double lo, double hi, const std::string& file, const std::string& field) {
    if (!v.is_number()) failAt(file, field, "must be a number, found " + foundText(v));
    double x = v.get<double>();
    if (!std::isfinite(x)) failAt(file, field, "must be finite");
    if (x < lo || x > hi) failAt(file, field, "is " + numberText(x) + ", outside " + rangeText(lo, hi));
    return x;
}

std::int64_t checkedInteger(const json& v, std::int64_t lo, std::int64_t hi, const std::string& file,
                            const std::string& field) {
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!v.is_number()) failAt(file, field, "must be an integer, found " + foundText(v));
    if (v.is_number_float()) {
        // Never cast: a JSON float (also any integer literal beyond 2^64,
        // which nlohmann stores as a float) is reported with its value.
        double x = v.get<double>();
        if (x < double(lo) || x > double(hi))
            failAt(file, field, "is " + numberText(x) + ", outside " + range);
        // "found 64.0": an integral value written as a real number.
        failAt(
            file, field,
            "must be an integer, found " + numberText(x) + (x == std::floor(x) ? ".0 (a real number)" : ""));
    }
    if (v.is_number_unsigned()) {
        std::uint64_t u = v.get<std::uint64_t>();
        if (hi < 0 || u > std::uint64_t(hi) || (lo > 0 && u < std::uint64_t(lo)))
            failAt(file, field, "is " + std::to_string(u) + ", outside " + range);
        return std::int64_t(u);
    }
    std::int64_t s = v.get<std::int64_t>();
    if (s < lo || s > hi) failAt(file, field, "is " + std::to_string(s) + ", outside " + range);
    return s;
}

double JsonReader::number(const std::string& key, double fallback, double lo, double hi) {
    const json* v = lookup(key);
    if (!v) return fallback;
    return checkedNumber(*v, lo, hi, file_, field(key));
}

double JsonReader::requiredNumber(const std::string& key, double lo, double hi) {
    if (!has(key)) failMissing(key);
    return number(key, 0, lo, hi);
}

int JsonReader::integer(const std::string& key, int fallback, int lo, int hi) {
    const json* v = lookup(key);
    if (!v) return fallback;
    return int(checkedInteger(*v, lo, hi, file_, field(key)));
}

int JsonReader::requiredInteger(const std::string& key, int lo, int hi) {
    if (!has(key)) failMissing(key);
    return integer(key, 0, lo, hi);
}

std::int64_t JsonReader::requiredInteger64(const std::string& key, std::int64_t lo, std::int64_t hi) {
    const json* v = lookup(key);
    if (!v) failMissing(key);
    return checkedInteger(*v, lo, hi, file_, field(key));
}

bool JsonReader::boolean(const std::string& key, bool fallback) {
    const json* v = lookup(key);
    if (!v) return fallback;
    if (!v->is_boolean()) fail(key, "must be true or false");
    return v->get<bool>();
}

bool JsonReader::requiredBoolean(const std::string& key) {
    if (!has(key)) failMissing(key);
    return boolean(key, false);
}

std::string JsonReader::string(const std::string& key, const std::string& fallback) {
    const json* v = lookup(key);
    if (!v) return fallback;
    if (!v->is_string()) fail(key, "must be a string");
    return v->get<std::string>();
}

std::string JsonReader::requiredString(const std::string& key) {
    if (!has(key)) failMissing(key);
    return string(key, "");
}

std::string JsonReader::choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& choices) {
    std::string s = string(key, fallback);
    if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
        std::string list;
        for (const auto& c : choices) list += (list.empty() ? "\"" : ", \"") + c + "\"";
        fail(key, "is \"" + s + "\", expected one of " + list);
    }
    return s;
}

std::vector<double> JsonReader::numberArray(const std::string& key, std::size_t n, double lo, double hi) {
    const json* v = lookup(key);
    if (!v->is_array() || v->size() != n) fail(key, "must be an array of " + std::to_string(n) + " numbers");
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i)
        out.push_back(checkedNumber((*v)[i], lo, hi, file_, field(entry(key, i))));
    return out;
}

const json& JsonReader::list(const std::string& key, std::size_t minLength, std::size_t maxLength) {
    const json* v = lookup(key);
    if (!v) failMissing(key);
    if (!v->is_array()) fail(key, "must be an array");
    if (v->size() < minLength || v->size() > maxLength)
        fail(key, "has " + std::to_string(v->size()) + " entries, " +
                      (minLength == maxLength
                           ? "expected " + std::to_string(minLength)
                           : "expected " + std::to_string(minLength) + " to " + std::to_string(maxLength)));
    return *v;
}

const json& JsonReader::tuple(const std::string& key, const json& array, std::size_t i, std::size_t n,
                              const char* what) {
    const json& t = array[i];
    if (!t.is_array() || t.size() != n)
        fail(entry(key, i), "must be an array of " + std::to_string(n) + " " + what);
    return t;
}

std::vector<double> JsonReader::numberList(const std::string& key, double lo, double hi,
                                           std::size_t minLength, std::size_t maxLength) {
    const json& v = list(key, minLength, maxLength);
    std::vector<double> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        out[i] = checkedNumber(v[i], lo, hi, file_, field(entry(key, i)));
    return out;
}

std::vector<int> JsonReader::integerList(const std::string& key, int lo, int hi, std::size_t minLength,
                                         std::size_t maxLength) {
    const json& v = list(key, minLength, maxLength);
    std::vector<int> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        out[i] = int(checkedInteger(v[i], lo, hi, file_, field(entry(key, i))));
    return out;
}

JsonReader JsonReader::object(const std::string& key) {
    const json* v = lookup(key);
    return JsonReader(v ? *v : json::object(), file_, field(key));
}

std::vector<JsonReader> JsonReader::objects(const std::string& key) {
    const json* v = lookup(key);
    std::vector<JsonReader> out;
    if (!v) return out;
    if (!v->is_array()) fail(key, "must be an array");
    if (v->size() > 100000) fail(key, "has more than 100000 entries");
    for (std::size_t i = 0; i < v->size(); ++i)
        out.emplace_back((*v)[i], file_, field(key) + "[" + std::to_string(i) + "]");
    return out;
}

void JsonReader::finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it) {
        if (read_.count(it.key())) continue;
        const std::string best = nearestWord(it.key(), std::vector<std::string>(read_.begin(), read_.end()));
        std::string hint = !best.empty() ? " (did you mean \"" + best + "\"?)" : "";
        throw InputError(file_, field(it.key()), "unknown key" + hint);
    }
}

std::string jsonMessage(const nlohmann::json::exception& e) {
    // Drop nlohmann's "[json.exception.parse_error.101] " prefix.
    std::string m = e.what();
    auto close = m.find("] ");
    return m.rfind("[json.exception", 0) == 0 && close != std::string::npos ? m.substr(close + 2) : m;
}

json parseJsonFile(const std::string& path) {
    std::string text = readFileBytes(path);
    try {
        return json::parse(text);
    } catch (const json::out_of_range& e) {
        throw InputError(path, "(json)", "invalid JSON: " + jsonMessage(e));
    } catch (const json::parse_error& e) {
        // Turn the byte offset into line:column for the message.
        std::size_t off = std::min<std::size_t>(e.byte, text.size());
        int line = 1, col = 1;
        for (std::size_t i = 0; i + 1 < off; ++i) {
            if (text[i] == '\n')
                ++line, col = 1;
            else
                ++col;
        }
        std::string msg = e.what();
        auto pos = msg.find("; ");
        throw InputError(path + ":" + std::to_string(line) + ":" + std::to_string(col), "(json)",
                         "syntax error" + (pos == std::string::npos ? "" : ": " + msg.substr(pos + 2)));
    }
}

int editDistance(const std::string& a, const std::string& b) {
    std::vector<int> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = int(j);
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = int(i);
        for (std::size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string nearestWord(const std::string& word, const std::vector<std::string>& candidates, int maxEdits) {
    std::string best;
    int bestD = 1 << 30;
    for (const std::string& c : candidates) {
        const int d = editDistance(word, c);
        if (d < bestD) bestD = d, best = c;
    }
    const int limit = maxEdits >= 0 ? maxEdits : std::max<int>(2, int(best.size()) / 2);
    return !best.empty() && bestD > 0 && bestD <= limit ? best : "";
}

}  // namespace turf
