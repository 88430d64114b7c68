// The square's eight symmetries as turned tiling picks them per cell
// (docs/design.md §1.4, tiling), for the geometry that must agree with the
// shader: the truth plants each cell's blades under its turn, the bake's
// turned context traces a path in a turned cell. The shader's own
// functions (shaders/btf_common.glsl cellTurn, turnedUv, turnedDirection)
// are the definition; this adds their inverses and whole points.
#pragma once

#include <utility>

#include <glm/vec3.hpp>

#include "btf/shader_cpu.h"

namespace turf {

// The turn of cell (i, j): the render's hash, called.
inline int cellTurnOf(int i, int j) {
    return shader::cellTurn(i, j);
}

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

// A point of the tile (tile units, the home tile [0, 1)^2 and the blades'
// reach beyond it; z is height) where cell (0, 0) shows it: turnedUv read
// backwards. Every turn maps the square onto itself.
inline glm::vec3 tileToCellPoint(glm::vec3 t, int turn) {
    if (turn & 1) t.x = 1.0f - t.x;
    if (turn & 2) t.y = 1.0f - t.y;
    if (turn & 4) std::swap(t.x, t.y);
    return t;
}

// A point of cell (0, 0) in the tile's frame (turnedUv on the whole point).
inline glm::vec3 cellToTilePoint(glm::vec3 p, int turn) {
    if (turn & 4) std::swap(p.x, p.y);
    if (turn & 1) p.x = 1.0f - p.x;
    if (turn & 2) p.y = 1.0f - p.y;
    return p;
}

}  // namespace turf
