#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <tiny_obj_loader.h>

#include "base/error.h"
#include "base/files.h"
#include "scene/mesh.h"

namespace turf {

namespace {

// tinyobjloader's messages end in newlines and may span several.
std::string oneLine(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ';';
    return s;
}

bool finiteNumber(const std::string& tok) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    return end != tok.c_str() && *end == '\0' && std::isfinite(x);
}

// A face corner: v, v/t, v//n or v/t/n, each a non-zero integer.
bool faceCorner(const std::string& tok) {
    std::size_t parts = 0, at = 0;
    while (true) {
        const std::size_t slash = tok.find('/', at);
        const std::string part = tok.substr(at, slash == std::string::npos ? std::string::npos : slash - at);
        ++parts;
        const bool optional = parts == 2 && slash != std::string::npos;  // v//n
        if (!(part.empty() && optional)) {
            char* end = nullptr;
            const long i = std::strtol(part.c_str(), &end, 10);
            if (part.empty() || *end != '\0' || i == 0) return false;
        }
        if (slash == std::string::npos) break;
        at = slash + 1;
    }
    return parts <= 3;
}

// The statements of the OBJ format, and tinyobjloader's own `t` and `vw`:
// known, so accepted; those turf reads are checked.
bool objStatement(const std::string& key) {
    static const char* const known[] = {
        "v",      "vn",         "vt",        "vp",     "f",        "l",        "p",    "o",
        "g",      "s",          "usemtl",    "mtllib", "cstype",   "deg",      "bmat", "step",
        "curv",   "curv2",      "surf",      "parm",   "trim",     "hole",     "scrv", "sp",
        "end",    "con",        "mg",        "bevel",  "c_interp", "d_interp", "lod",  "usemap",
        "maplib", "shadow_obj", "trace_obj", "ctech",  "stech",    "t",        "vw"};
    for (const char* k : known)
        if (key == k) return true;
    return false;
}

// One line, `at` its file:line. A # starts a comment, except after a face,
// line or point (tinyobjloader refuses it there: said here in words).
void checkObjLine(const std::string& at, const std::string& line) {
    std::istringstream ss(line.substr(0, line.find('#')));
    std::string key, tok;
    if (!(ss >> key)) return;
    std::vector<std::string> args;
    while (ss >> tok) args.push_back(tok);
    const std::size_t n = args.size();
    auto numbers = [&](std::size_t lo, std::size_t hi, const char* what) {
        if (n < lo || n > hi) throw InputError(at, key, "has " + std::to_string(n) + " values; " + what);
        for (const std::string& a : args)
            if (!finiteNumber(a)) throw InputError(at, key, "\"" + a + "\" is not a finite number");
    };
    if (key == "v") {
        numbers(3, n == 6 ? 6 : 4, "a vertex is x y z [w] or x y z r g b");
    } else if (key == "vn") {
        numbers(3, 3, "a normal is x y z");
    } else if (key == "vt") {
        numbers(1, 3, "a texture coordinate is u [v [w]]");
    } else if (key == "f" || key == "l" || key == "p") {
        if (line.find('#') != std::string::npos)
            throw InputError(at, key, "has a comment after it; put the comment on a line of its own");
        const std::size_t least = key == "f" ? 3 : key == "l" ? 2 : 1;
        if (n < least)
            throw InputError(
                at, key, "has " + std::to_string(n) + " corners; needs at least " + std::to_string(least));
        for (const std::string& a : args)
            if (!faceCorner(a))
                throw InputError(at, key, "\"" + a + "\" is not a vertex reference (v, v/t, v//n or v/t/n)");
    } else if (!objStatement(key)) {
        throw InputError(at, key, "is not an OBJ statement (v, vn, vt, f, l, p, o, g, s, usemtl, ...)");
    }
}

// Every line checked before tinyobjloader reads the file, which takes
// "nan" and "inf" as 0, a "v" with two coordinates, and any unknown line
// without a word: each is refused here with its line number. A line ends at
// \n, \r\n or a lone \r, as tinyobjloader splits them.
void checkObjLines(const std::filesystem::path& path) {
    const std::string file = path.string(), text = readFileBytes(path);
    int no = 1;
    std::size_t start = 0;
    for (std::size_t i = 0; i <= text.size(); ++i) {
        if (i < text.size() && text[i] != '\n' && text[i] != '\r') continue;
        checkObjLine(file + ":" + std::to_string(no), text.substr(start, i - start));
        if (i + 1 < text.size() && text[i] == '\r' && text[i + 1] == '\n') ++i;  // \r\n is one end
        ++no;
        start = i + 1;
    }
}

}  // namespace

Mesh loadObj(const std::filesystem::path& path) {
    const std::string file = path.string();
    if (!std::filesystem::exists(path)) throw InputError(file, "(file)", "does not exist");
    // Bounded before parsing: a 512 MiB OBJ is far beyond a proxy surface.
    if (std::filesystem::file_size(path) > (512u << 20))
        throw InputError(file, "(file)", "is larger than 512 MiB");
    checkObjLines(path);
    tinyobj::ObjReaderConfig cfg;
    cfg.triangulate = true;
    cfg.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(file, cfg))
        throw InputError(file, "(obj)", "cannot be parsed: " + oneLine(reader.Error()));
    const auto& attrib = reader.GetAttrib();
    const std::size_t nv = attrib.vertices.size() / 3;
    if (nv == 0) throw InputError(file, "v", "has no vertices");
    if (nv > 50'000'000) throw InputError(file, "v", "more than 50 million vertices");
    Mesh m;
    for (std::size_t i = 0; i < nv; ++i) {
        glm::vec3 p(attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]);
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw InputError(file, "v " + std::to_string(i + 1), "is not finite");
        m.positions.push_back(p);
    }
    for (const auto& shape : reader.GetShapes())
        for (std::size_t k = 0; k < shape.mesh.indices.size(); ++k) {
            int vi = shape.mesh.indices[k].vertex_index;
            if (vi < 0 || std::size_t(vi) >= nv)
                throw InputError(file, "f (shape \"" + shape.name + "\")",
                                 "vertex index " + std::to_string(vi + 1) + " out of range");
            m.indices.push_back(std::uint32_t(vi));
        }
    if (m.indices.empty()) throw InputError(file, "f", "has no faces");
    computeNormals(m);
    return m;
}

}  // namespace turf
