// `turf view`: the GL back end in a window. Orbit (left drag) and fly (W A S
// D, Q E), drag the sun (right drag), a key per effect, keys for the
// coefficient counts, frame time in the title, P writes the PNG that
// `turf render --backend gl` would. With `frames` > 0 it runs a scripted
// orbit without input, writes `screenshot` and returns.
#pragma once

#include <string>

#include "scene/frame.h"

namespace turf::gpu {

struct ViewerOptions {
    int frames = 0;          // > 0: scripted run of this many frames, then exit
    std::string screenshot;  // PNG written at the end of a scripted run, or on P
};

int runViewer(Frame& frame, const ViewerOptions& options);

}  // namespace turf::gpu
