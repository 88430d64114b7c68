#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <tiny_obj_loader.h>

#include "base/error.h"
#include "scene/mesh.h"

namespace turf {

Mesh loadObj(const std::filesystem::path& path) {
    const std::string file = path.string();
    if (!std::filesystem::exists(path)) throw InputError(file, "(file)", "does not exist");
    // Bounded before parsing: a 512 MiB OBJ is far beyond a proxy surface.
    if (std::filesystem::file_size(path) > (512u << 20))
        throw InputError(file, "(file)", "is larger than 512 MiB");
    // tinyobjloader reads "nan" and "inf" as 0 without a word: check every
    // vertex line first, so a bad number is named with its line.
    {
        std::ifstream in(path);
        std::string line;
        for (int no = 1; std::getline(in, line); ++no) {
            if (line.size() < 2 || line[0] != 'v' || (line[1] != ' ' && line[1] != '\t')) continue;
            std::istringstream ss(line.substr(2));
            std::string tok;
            for (int k = 0; ss >> tok && k < 3; ++k) {
                char* end = nullptr;
                double x = std::strtod(tok.c_str(), &end);
                if (end == tok.c_str() || *end != '\0' || !std::isfinite(x))
                    throw InputError(file + ":" + std::to_string(no), "v",
                                     "\"" + tok + "\" is not a finite number");
            }
        }
    }
    tinyobj::ObjReaderConfig cfg;
    cfg.triangulate = true;
    cfg.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(file, cfg))
        throw InputError(file, "(obj)", "cannot be parsed: " + reader.Error());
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
