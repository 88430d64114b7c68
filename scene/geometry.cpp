#include "scene/geometry.h"

namespace turf {

SceneGeometry buildGeometry(const Scene& s, float layerHeight) {
    SceneGeometry g;
    g.soil = buildTerrain(s.terrain, s.grass.tileSize);
    g.proxy = liftAlongNormals(g.soil, layerHeight);
    for (const Occluder& o : s.occluders) g.occluders.push_back(buildOccluder(o, s.terrain));
    return g;
}

}  // namespace turf
