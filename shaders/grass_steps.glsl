// The grass fragment stage composed: grassSteps runs the paper's steps
// (grass.glsl) and turf's additions (grass_additions.glsl) in order and keeps
// every step's values; grassFragment is what a render keeps. The step list
// TURF_GRASS_STEP_VALUES is what the parity reports, `turf trace` and the
// oracle's step replay read, by step name.

// The intermediates of every step, in the order they are computed: what
// `turf parity` compares step by step to say where a GPU's arithmetic first
// leaves the oracle's (docs/parity.md). A render keeps only `fragment`; the
// rest is dead code there.
struct GrassSteps {
    TileCell cell;               // step cell (aperiodic tiling: the cell's turn and shift)
    GrassDirections directions;  // step directions
    GrassDepth depth;            // step depth (computed before the colour)
    vec4 coefficients[3];        // step coefficients: 0..3 of Y, Cb, Cr (zero with parallax: a set per view)
    vec3 ycbcr;                  // step colour: the blended texels, before the sun
    GrassSun sun;                // step sun
    GrassFragment fragment;      // step output
};

// The steps' values as one list: STEP(step, name, value of a GrassSteps s),
// expanded by the GL replay of the steps (gpu/glsl/replay_steps.frag) and by
// the oracle (raster/renderer.h grassStepValues), in the order they are
// computed; `step` is the step's name (the footprint step has no value of
// its own here: its texels and weights show in what follows). Only /* */
// comments inside the list.
#define TURF_GRASS_STEP_VALUES(STEP)                              \
    STEP(cell, cell_turn, float(s.cell.turn))                     \
    STEP(cell, cell_shift_u, s.cell.shift.x)                      \
    STEP(cell, cell_shift_v, s.cell.shift.y)                      \
    STEP(directions, view_weight_0, s.directions.view.w.x)        \
    STEP(directions, view_weight_1, s.directions.view.w.y)        \
    STEP(directions, view_weight_2, s.directions.view.w.z)        \
    STEP(directions, view_id_0, float(s.directions.view.ids.x))   \
    STEP(directions, view_id_1, float(s.directions.view.ids.y))   \
    STEP(directions, view_id_2, float(s.directions.view.ids.z))   \
    STEP(directions, light_weight_0, s.directions.light.w.x)      \
    STEP(directions, light_weight_1, s.directions.light.w.y)      \
    STEP(directions, light_weight_2, s.directions.light.w.z)      \
    STEP(directions, light_id_0, float(s.directions.light.ids.x)) \
    STEP(directions, light_id_1, float(s.directions.light.ids.y)) \
    STEP(directions, light_id_2, float(s.directions.light.ids.z)) \
    STEP(depth, exit_distance, s.depth.exitDistance)              \
    STEP(depth, reach_depth, s.depth.reachDepth)                  \
    STEP(depth, coverage, s.depth.coverage)                       \
    STEP(depth, reached, s.depth.reached)                         \
    STEP(depth, distance_sum, s.depth.distanceSum)                \
    STEP(depth, keep, float(s.depth.keep))                        \
    STEP(depth, depth, s.depth.depth)                             \
    STEP(depth, point_x, s.depth.point.x)                         \
    STEP(depth, point_y, s.depth.point.y)                         \
    STEP(depth, point_z, s.depth.point.z)                         \
    STEP(coefficients, coefficient_y0, s.coefficients[0].x)       \
    STEP(coefficients, coefficient_y1, s.coefficients[0].y)       \
    STEP(coefficients, coefficient_y2, s.coefficients[0].z)       \
    STEP(coefficients, coefficient_y3, s.coefficients[0].w)       \
    STEP(coefficients, coefficient_cb0, s.coefficients[1].x)      \
    STEP(coefficients, coefficient_cb1, s.coefficients[1].y)      \
    STEP(coefficients, coefficient_cb2, s.coefficients[1].z)      \
    STEP(coefficients, coefficient_cb3, s.coefficients[1].w)      \
    STEP(coefficients, coefficient_cr0, s.coefficients[2].x)      \
    STEP(coefficients, coefficient_cr1, s.coefficients[2].y)      \
    STEP(coefficients, coefficient_cr2, s.coefficients[2].z)      \
    STEP(coefficients, coefficient_cr3, s.coefficients[2].w)      \
    STEP(colour, y, s.ycbcr.x)                                    \
    STEP(colour, cb, s.ycbcr.y)                                   \
    STEP(colour, cr, s.ycbcr.z)                                   \
    STEP(sun, horizon, s.sun.horizon)                             \
    STEP(sun, visibility, s.sun.visibility)                       \
    STEP(sun, self_shadow, s.sun.selfShadow)                      \
    STEP(sun, direct, s.sun.direct)                               \
    STEP(sun, sky_y, s.sun.sky.x)                                 \
    STEP(sun, sky_cb, s.sun.sky.y)                                \
    STEP(sun, sky_cr, s.sun.sky.z)                                \
    STEP(output, red, s.fragment.color.x)                         \
    STEP(output, green, s.fragment.color.y)                       \
    STEP(output, blue, s.fragment.color.z)                        \
    STEP(output, alpha, s.fragment.color.w)

#define TURF_COUNT_STEP(step, name, value) +1
const int GRASS_STEP_VALUES = 0 TURF_GRASS_STEP_VALUES(TURF_COUNT_STEP);

// The steps of a fragment a fractional coverage pass does not draw: the
// cell, directions and depth so far, the rest zero, and no fragment. A
// group that has a lane to draw runs on, so an undrawn fragment's step
// values depend on its group (its output does not: it is never kept).
GrassSteps undrawnSteps(TileCell cell, GrassDirections d, GrassDepth z) {
    GrassSteps st;
    st.cell = cell;
    st.directions = d;
    st.depth = z;
    st.coefficients[0] = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    st.coefficients[1] = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    st.coefficients[2] = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    st.ycbcr = vec3(0.0f, 0.0f, 0.0f);
    st.sun.horizon = 0.0f;
    st.sun.visibility = 0.0f;
    st.sun.selfShadow = 0.0f;
    st.sun.direct = 0.0f;
    st.sun.sky = vec3(0.0f, 0.0f, 0.0f);
    st.fragment.color = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    st.fragment.depth = z.depth;
    st.fragment.keep = false;
    return st;
}

// Pass 2's test before any texel is read (grass.glsl mayBePartial): the
// depth step of a fragment whose every ray meets every sample, which pass
// 2 never draws. Its coverage and distances are left 0: not computed.
GrassDepth wholeDepth(LayerRay r, GrassInputs inputs) {
    GrassDepth z;
    z.exitDistance = r.exitDistance;
    z.reachDepth = r.reachDepth;
    z.entryDistance = r.entryDistance;
    z.coverage = 0.0f;
    z.reached = 0.0f;
    z.distanceSum = 0.0f;
    z.keep = false;
    z.depth = inputs.fragCoordZ;
    z.point = inputs.worldPos;
    z.alpha = 1.0f;
    return z;
}

// The fragment stage: the eight steps (depth before colour; parallax
// between them). `tex` holds the textures of TURF_GRASS_TEXTURES.
GrassSteps grassSteps(GrassInputs cellInputs, GrassParams p, GrassTextures tex) {
    TileCell cell = tileCellOf(cellInputs.uv, p);
    GrassInputs inputs = inCellFrame(cellInputs, cell, p);
    // Fractional coverage's pass 2 draws only fragments some ray of whose
    // pixel leaves the layer before the soil: a group with none stops here,
    // before its directions and texels (the same bits: pass 2 keeps none).
    // The ray's path through the layer, once: the test below and the depth
    // step read the same values (precise: on GL, rounded as the full path's
    // whatever the pass).
    precise LayerRay r = layerRay(inputs, p);
    if (p.coveragePass == 2) {
        if (!anyLane(mayBePartial(r, p))) {
            GrassDirections none;
            none.view.ids = ivec3(0, 0, 0);
            none.view.w = vec3(0.0f, 0.0f, 0.0f);
            none.light = none.view;
            return undrawnSteps(cell, none, wholeDepth(r, inputs));
        }
    }
    GrassDirections d =
        grassDirections(inputs, p, tex.viewTopology, tex.viewPoints, tex.lightTopology, tex.lightPoints);
    PyramidLod lod = pyramidLod(inputs.worldPos, inputs.viewLocal, p);
    TexelFootprint f = pyramidFootprint(inputs.uv, lod, p);
    // The depth step first: its distance places parallax's footprints (the
    // coefficients and colour steps do not feed it, so the order changes no bit).
    GrassDepth z = grassDepth(d, f, inputs, r, p, tex.depthMaps, tex.depthShares, tex.viewPoints);
    GrassSteps st;
    st.cell = cell;
    // Fractional coverage's passes (grass.glsl grassDepth) each keep few of
    // the fragments the other draws: where none of them is kept here, the
    // colour is never seen (the paper's single pass keeps every step).
    if (p.coveragePass != 0 && !anyLane(z.keep)) return undrawnSteps(cell, d, z);
    ViewFootprints vf = viewFootprints(d, f, lod, inputs, z, p, tex.viewPoints);
    vec3 ycbcr;
    vec4 zero = vec4(0.0f, 0.0f, 0.0f, 0.0f);
    st.coefficients[0] = zero;
    st.coefficients[1] = zero;
    st.coefficients[2] = zero;
    if (p.parallax != 0) {
        ycbcr = blendViews(grassViewTexels(d, vf, inputs, p, tex.mean, tex.eigenY, tex.eigenCb, tex.eigenCr,
                                           tex.weightsY, tex.weightsCb, tex.weightsCr));
    } else {
        GrassTexels t = grassTexels(d, f, inputs, p, tex.mean, tex.eigenY, tex.eigenCb, tex.eigenCr, tex.weightsY,
                                    tex.weightsCb, tex.weightsCr);
        ycbcr = blendTexels(t, f, p);
        st.coefficients[0] = t.first[0];
        st.coefficients[1] = t.first[1];
        st.coefficients[2] = t.first[2];
    }
    // Run-time self-shadowing follows the bake's rays: level 0's texels.
    GrassSun s = grassSun(d, texelFootprint(inputs.uv, p), vf, inputs, z, p, tex.viewTopology, tex.viewPoints,
                          tex.depthMaps, tex.skyMaps, tex.shadowMap);
    st.directions = d;
    st.depth = z;
    st.ycbcr = ycbcr;
    st.sun = s;
    st.fragment = grassOutput(sunlit(ycbcr, s, p), z, p);
    return st;
}

// The fragment stage's output alone (what a render keeps).
GrassFragment grassFragment(GrassInputs inputs, GrassParams p, GrassTextures tex) {
    return grassSteps(inputs, p, tex).fragment;
}
