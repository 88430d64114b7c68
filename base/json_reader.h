// Strict reading of a JSON object (STYLE.md habit 7: reject what nobody read).
// Every getter records the key; finish() turns any key that nothing asked for
// into an error that names it and suggests the nearest known key. Every error
// is "file: field: what is wrong".
#pragma once

#include <array>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace turf {

class JsonReader {
public:
    // `path` is the dotted field name of this object ("" at the top).
    JsonReader(const nlohmann::json& j, std::string file, std::string path);

    bool has(const std::string& key) const;
    double number(const std::string& key, double fallback, double lo, double hi);
    double requiredNumber(const std::string& key, double lo, double hi);
    int integer(const std::string& key, int fallback, int lo, int hi);
    bool boolean(const std::string& key, bool fallback);
    std::string string(const std::string& key, const std::string& fallback);
    std::string requiredString(const std::string& key);
    // One of the words in `choices`.
    std::string choice(const std::string& key, const std::string& fallback,
                       const std::vector<std::string>& choices);
    // A fixed-length array of finite numbers in [lo, hi].
    template <std::size_t N>
    std::array<double, N> numbers(const std::string& key, std::array<double, N> fallback, double lo,
                                  double hi, bool required = false);
    JsonReader object(const std::string& key);  // empty object when absent
    // An array of objects (each read with its own JsonReader).
    std::vector<JsonReader> objects(const std::string& key);
    const nlohmann::json* raw(const std::string& key);  // marks the key read

    // Throws for the first key nothing read.
    void finish() const;

    std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    const std::string& file() const { return file_; }

private:
    const nlohmann::json* lookup(const std::string& key);
    [[noreturn]] void fail(const std::string& key, const std::string& what) const;
    std::vector<double> numberArray(const std::string& key, std::size_t n, double lo, double hi);

    nlohmann::json j_;
    std::string file_, path_;
    std::set<std::string> read_;
};

template <std::size_t N>
std::array<double, N> JsonReader::numbers(const std::string& key, std::array<double, N> fallback, double lo,
                                          double hi, bool required) {
    if (!has(key)) {
        if (required) fail(key, "missing");
        read_.insert(key);
        return fallback;
    }
    std::vector<double> v = numberArray(key, N, lo, hi);
    std::array<double, N> a;
    for (std::size_t i = 0; i < N; ++i) a[i] = v[i];
    return a;
}

// nlohmann's message without its "[json.exception...]" prefix.
std::string jsonMessage(const nlohmann::json::exception& e);
// Reads a whole JSON file; a syntax error names the file, line and column.
nlohmann::json parseJsonFile(const std::string& path);

// Levenshtein distance, for "did you mean" suggestions.
int editDistance(const std::string& a, const std::string& b);

}  // namespace turf
