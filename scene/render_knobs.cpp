#include "scene/render_knobs.h"

namespace turf {

Scene withKnobs(Scene s, const RenderKnobs& k) {
    auto set = [](auto& field, const auto& knob) {
        if (knob) field = *knob;
    };
    set(s.grass.lumaCoefficients, k.lumaCoefficients);
    set(s.grass.chromaCoefficients, k.chromaCoefficients);
    set(s.effects.seamBlending, k.seamBlending);
    set(s.effects.lod, k.lod);
    set(s.effects.pyramid, k.pyramid);
    set(s.effects.shadows, k.shadows);
    set(s.effects.selfShadows, k.selfShadows);
    set(s.grass.nearestDirection, k.nearestDirection);
    set(s.grass.parallax, k.parallax);
    set(s.shadowMapSize, k.shadowMapSize);
    set(s.camera.samples, k.samples);
    set(s.effects.coverage, k.coverage);
    return s;
}

}  // namespace turf
