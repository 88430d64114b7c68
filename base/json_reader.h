// Strict reading of a JSON object (docs/style.md §7: reject what nobody read).
// Every getter records the key; finish() turns any key that nothing asked for
// into an error that names it and suggests the nearest known key. Every error
// is "file: field: what is wrong".
//
// Every number turf narrows (to int, float, a size) goes through here: an
// integer must be a JSON integer inside its range before it is converted (a
// JSON float is never cast to an integer: nlohmann's get<int>() would, and a
// float outside int's range is undefined behaviour), and a real number must be
// finite and inside its range before it becomes a float.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include <nlohmann/json.hpp>

namespace turf {

// One JSON value checked before it is narrowed; `field` names it in the
// InputError ("file: field: what is wrong"). checkedNumber: a finite number
// in [lo, hi]. checkedInteger: a JSON integer in [lo, hi] (lo and hi within
// +-2^53); a float is refused with its value, "is 4.04444e+68, outside
// [0, 2147483647]" or "must be an integer, found 2.5".
double checkedNumber(const nlohmann::json& v, double lo, double hi, const std::string& file,
                     const std::string& field);
std::int64_t checkedInteger(const nlohmann::json& v, std::int64_t lo, std::int64_t hi,
                            const std::string& file, const std::string& field);

class JsonReader {
public:
    // `path` is the dotted field name of this object ("" at the top).
    JsonReader(const nlohmann::json& j, std::string file, std::string path);

    bool has(const std::string& key) const;
    double number(const std::string& key, double fallback, double lo, double hi);
    double requiredNumber(const std::string& key, double lo, double hi);
    int integer(const std::string& key, int fallback, int lo, int hi);
    int requiredInteger(const std::string& key, int lo, int hi);
    // A 64-bit integer (byte counts, seeds); lo and hi within +-2^53.
    std::int64_t requiredInteger64(const std::string& key, std::int64_t lo, std::int64_t hi);
    bool boolean(const std::string& key, bool fallback);
    bool requiredBoolean(const std::string& key);
    std::string string(const std::string& key, const std::string& fallback);
    std::string requiredString(const std::string& key);
    // One of the words in `choices`.
    std::string choice(const std::string& key, const std::string& fallback,
                       const std::vector<std::string>& choices);
    // A fixed-length array of finite numbers in [lo, hi].
    template <std::size_t N>
    std::array<double, N> numbers(const std::string& key, std::array<double, N> fallback, double lo,
                                  double hi, bool required = false);
    // Arrays of any length in [minLength, maxLength], required. Each entry is
    // checked as number() and integer() check one value; an error names the
    // entry ("views.hull[3]", "views.grid.cells[167][0]").
    std::vector<double> numberList(const std::string& key, double lo, double hi, std::size_t minLength,
                                   std::size_t maxLength);
    std::vector<int> integerList(const std::string& key, int lo, int hi, std::size_t minLength,
                                 std::size_t maxLength);
    // Arrays of fixed-size tuples: [[x, y, z], ...] or [[first, count], ...].
    template <std::size_t N>
    std::vector<std::array<double, N>> numberTuples(const std::string& key, double lo, double hi,
                                                    std::size_t minLength, std::size_t maxLength) {
        return tuples<double, N>(key, lo, hi, minLength, maxLength);
    }
    template <std::size_t N>
    std::vector<std::array<int, N>> integerTuples(const std::string& key, int lo, int hi,
                                                  std::size_t minLength, std::size_t maxLength) {
        return tuples<int, N>(key, lo, hi, minLength, maxLength);
    }
    // For tuples of mixed types: the array at `key` (required) with its length
    // checked, and entry i of it, an array of n values (`what` names them in
    // the message: "must be an array of 2 integers"). Check each value with
    // checkedNumber / checkedInteger and field(entry(entry(key, i), k)).
    const nlohmann::json& list(const std::string& key, std::size_t minLength, std::size_t maxLength);
    const nlohmann::json& tuple(const std::string& key, const nlohmann::json& array, std::size_t i,
                                std::size_t n, const char* what);
    static std::string entry(const std::string& key, std::size_t i) {
        return key + "[" + std::to_string(i) + "]";
    }
    JsonReader object(const std::string& key);  // empty object when absent
    // An array of objects (each read with its own JsonReader).
    std::vector<JsonReader> objects(const std::string& key);
    const nlohmann::json* raw(const std::string& key);  // marks the key read

    // Throws for the first key nothing read.
    void finish() const;

    std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
    const std::string& file() const { return file_; }

private:
    template <class T, std::size_t N>
    std::vector<std::array<T, N>> tuples(const std::string& key, T lo, T hi, std::size_t minLength,
                                         std::size_t maxLength);
    const nlohmann::json* lookup(const std::string& key);
    [[noreturn]] void fail(const std::string& key, const std::string& what) const;
    [[noreturn]] void failMissing(const std::string& key) const;
    std::vector<double> numberArray(const std::string& key, std::size_t n, double lo, double hi);

    nlohmann::json j_;
    std::string file_, path_;
    std::set<std::string> read_;
};

template <std::size_t N>
std::array<double, N> JsonReader::numbers(const std::string& key, std::array<double, N> fallback, double lo,
                                          double hi, bool required) {
    if (!has(key)) {
        if (required) failMissing(key);
        read_.insert(key);
        return fallback;
    }
    std::vector<double> v = numberArray(key, N, lo, hi);
    std::array<double, N> a;
    for (std::size_t i = 0; i < N; ++i) a[i] = v[i];
    return a;
}

// Both tuple readers are one loop; T picks the check (int: checkedInteger,
// double: checkedNumber) and the word in the message.
template <class T, std::size_t N>
std::vector<std::array<T, N>> JsonReader::tuples(const std::string& key, T lo, T hi, std::size_t minLength,
                                                 std::size_t maxLength) {
    const nlohmann::json& v = list(key, minLength, maxLength);
    std::vector<std::array<T, N>> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) {
        const nlohmann::json& t = tuple(key, v, i, N, std::is_integral_v<T> ? "integers" : "numbers");
        for (std::size_t k = 0; k < N; ++k) {
            const std::string f = field(entry(entry(key, i), k));
            if constexpr (std::is_integral_v<T>)
                out[i][k] = T(checkedInteger(t[k], lo, hi, file_, f));
            else
                out[i][k] = checkedNumber(t[k], lo, hi, file_, f);
        }
    }
    return out;
}

// nlohmann's message without its "[json.exception...]" prefix.
std::string jsonMessage(const nlohmann::json::exception& e);
// Reads a whole JSON file; a syntax error names the file, line and column.
nlohmann::json parseJsonFile(const std::string& path);

// Levenshtein distance, for "did you mean" suggestions.
int editDistance(const std::string& a, const std::string& b);
// The candidate nearest to `word` when it is near enough to be a typo of it,
// else "": at most `maxEdits` edits, or by default 2 or half the
// candidate's length, whichever is more (scene keys). `word` itself is no
// suggestion: a word that is already right needs none.
std::string nearestWord(const std::string& word, const std::vector<std::string>& candidates,
                        int maxEdits = -1);

}  // namespace turf
