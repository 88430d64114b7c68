// samplePass (scene/frame.h) on its own: the GL renderer's one need of
// scene/ beyond the Frame's fields, so that turf-replay can draw a kit's
// frame without linking the frame's preparation (gpu/CMakeLists.txt).
#include "scene/frame.h"
#include "scene/pixel_samples.h"

namespace turf {

PassUniforms samplePass(const Frame& f, int s) {
    const Camera& cam = f.scene.camera;
    const glm::vec2 offset = sampleOffset(cam.samples, s);
    PassUniforms u{f.grass, f.occluders};
    u.grass.viewProj = jitteredViewProj(f.grass.viewProj, offset, cam.width, cam.height);
    for (LambertUniforms& o : u.occluders)
        o.viewProj = jitteredViewProj(o.viewProj, offset, cam.width, cam.height);
    return u;
}

}  // namespace turf
