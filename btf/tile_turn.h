// How turned tiling's cell shows the tile (docs/design.md §1.4, tiling), for
// the geometry that must agree with the shader: the truth plants each
// cell's blades so, the bake's turned context traces a path in such a cell.
// The shader's own functions (shaders/btf_common.glsl cellHash, cellTurn,
// cellShift, turnedUv, turnedDirection) are the definition; this adds their
// inverses and whole points.
#pragma once

#include <utility>

#include <glm/common.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "btf/shader_cpu.h"

namespace turf {

// A direction in a cell's frame seen in the tile's (the shader's).
inline glm::vec3 cellToTileDirection(glm::vec3 d, int turn) {
    return shader::turnedDirection(d, turn);
}

// A direction in the tile's frame seen in the cell's: the mirrors undone,
// then the swap.
inline glm::vec3 tileToCellDirection(glm::vec3 d, int turn) {
    if (turn & 1) d.x = -d.x;
    if (turn & 2) d.y = -d.y;
    if (turn & 4) std::swap(d.x, d.y);
    return d;
}

// A point of the tile, before the shift, where cell (0, 0) shows it under
// `turn`: turnedUv read backwards. Every turn maps the square onto itself.
inline glm::vec3 tileToCellPoint(glm::vec3 t, int turn) {
    if (turn & 1) t.x = 1.0f - t.x;
    if (turn & 2) t.y = 1.0f - t.y;
    if (turn & 4) std::swap(t.x, t.y);
    return t;
}

// A point of cell (0, 0) in the tile's frame, before the shift (turnedUv on
// the whole point).
inline glm::vec3 cellToTilePoint(glm::vec3 p, int turn) {
    if (turn & 4) std::swap(p.x, p.y);
    if (turn & 1) p.x = 1.0f - p.x;
    if (turn & 2) p.y = 1.0f - p.y;
    return p;
}

// How one cell shows the tile: its turn and shift (tile units).
struct CellTiling {
    int turn = 0;
    glm::vec2 shift{0.0f};

    // The cell (i, j) of a field with turned tiling: the render's hash, called.
    static CellTiling of(int i, int j) {
        const int hash = shader::cellHash(i, j);
        return {shader::cellTurn(hash), shader::cellShift(hash)};
    }
    // A blade rooted at `root` (the tile's frame, in [0, 1)^2) stands in the
    // cell moved by whole tiles so that its root, less the shift, lies in
    // [0, 1)^2: the offset its points lose before the turn.
    glm::vec2 bladeOffset(glm::vec3 root) const { return shift + glm::floor(glm::vec2(root) - shift); }
    // A point of the tile in cell (0, 0)'s frame, moved by `offset`; and back.
    glm::vec3 inCell(glm::vec3 t, glm::vec2 offset) const {
        return tileToCellPoint(t - glm::vec3(offset, 0.0f), turn);
    }
    glm::vec3 inTile(glm::vec3 p, glm::vec2 offset) const {
        return cellToTilePoint(p, turn) + glm::vec3(offset, 0.0f);
    }
};

}  // namespace turf
