// The interface of the shader stages, declared once (docs/design.md §3):
// the uniform structs and the grass fragment stage's inputs and outputs. Both back ends
// compile this file — GLSL as it stands, C++ through shaders/interface.h —
// and expand the same field lists: the struct declarations below; in gpu/
// the uniform setters and the list of uniform names the tests check against
// the linked program. Needs the GLSL types only (no functions).

// One line per uniform: FIELD(type, name). Only /* */ comments inside a
// list (a // comment would swallow the line continuation).
#define TURF_GRASS_PARAMS(FIELD)                                                          \
    FIELD(mat4, viewProj)                                                                 \
    FIELD(vec3, eye)                                                                      \
    FIELD(vec3, sunDirection)   /* world space, unit, toward the sun */                  \
    FIELD(vec3, sunRadiance)                                                              \
    FIELD(float, tileSize)      /* metres per tile (tile coordinates are world / it) */  \
    FIELD(float, layerHeight)   /* metres from the soil to the proxy surface */          \
    FIELD(float, lodPixelAngle) /* level of detail: radians per pixel; 0 = off */        \
    FIELD(int, btfWidth)                                                                  \
    FIELD(int, btfHeight)                                                                 \
    FIELD(int, numViews)                                                                  \
    FIELD(int, coefY)           /* coefficients used per channel (<= stored) */          \
    FIELD(int, coefCb)                                                                    \
    FIELD(int, coefCr)                                                                    \
    FIELD(int, silhouettes)     /* effects, 0 or 1 (docs/design.md §5) */                \
    FIELD(int, depthOffset)                                                               \
    FIELD(int, seamBlending)                                                              \
    FIELD(int, chroma)                                                                    \
    FIELD(int, nearestDirection) /* 1: the nearest sampled view and light alone */         \
    FIELD(int, parallax)        /* 1: each sampled view looked up where it saw the point */ \
    FIELD(float, lowestLightZ)  /* z of the light set's lowest direction (sun.glsl) */     \
    FIELD(int, shadows)         /* 1: look the sun's shadow map up */                      \
    FIELD(mat4, sunViewProj)    /* world -> the shadow map's clip space */                \
    FIELD(int, shadowMapSize)   /* texels per side */                                     \
    FIELD(float, shadowTexelMeters)                                                       \
    FIELD(int, selfShadows)     /* 1: self-shadowing at run time (a shadow-free BTF) */     \
    FIELD(int, pyramidLevels)   /* the BTF pyramid's levels; <= 1: no filtering */           \
    FIELD(float, pixelAngle)    /* radians per sample at the image centre */                \
    FIELD(ivec4, levelCoefY0)   /* luma coefficients used at pyramid levels 0-3 (LoD) */     \
    FIELD(ivec4, levelCoefY1)   /* ... and at levels 4-7 */                                  \
    FIELD(int, layerBounded)    /* 1: the terrain ends at the rectangle layerMin..layerMax */ \
    FIELD(vec3, layerMin)       /* world x, y of that rectangle's corners (z unused) */      \
    FIELD(vec3, layerMax)                                                                 \
    FIELD(int, coveragePass)    /* 0 the paper's discard; 1, 2 fractional coverage's passes */ \
    FIELD(float, depthShareScale) /* depthShares' bins per tile unit of depth (DEPTH_SHARE_BINS over the asset's layer) */ \
    FIELD(int, tiling)          /* 0 the periodic tile; 1 turned and shifted per cell (btf_common.glsl cellHash) */

#define TURF_LAMBERT_PARAMS(FIELD)                                \
    FIELD(mat4, viewProj)                                         \
    FIELD(vec3, sunDirection)   /* world, unit, toward the sun */ \
    FIELD(vec3, sunRadiance)                                      \
    FIELD(vec3, skyRadiance)                                      \
    FIELD(vec3, albedo)                                           \
    FIELD(int, shadows)                                           \
    FIELD(mat4, sunViewProj)                                      \
    FIELD(int, shadowMapSize)                                     \
    FIELD(float, shadowTexelMeters)                               \
    FIELD(int, grassShadows)  /* 1: the blades shade it (grass_additions.glsl) */ \
    FIELD(float, layerHeight)                                     \
    FIELD(float, tileSize)                                        \
    FIELD(int, btfWidth)                                          \
    FIELD(int, btfHeight)                                         \
    FIELD(int, tiling)

// The grass fragment stage's textures, in one list: FIELD(type, name). Packed
// by btf/btf_textures.cpp, the one packer; W is the pyramid atlas's width
// (levelOrigin, btf_common.glsl), H the tile's height.
#define TURF_GRASS_TEXTURES(FIELD)                                                           \
    FIELD(isampler2D, viewTopology)  /* the view set's lookup grid and triangles */         \
    FIELD(sampler2D, viewPoints)     /* its directions' paraboloid points */                \
    FIELD(isampler2D, lightTopology) /* the light set's, alike */                           \
    FIELD(sampler2D, lightPoints)                                                           \
    FIELD(sampler2D, mean)           /* W x H, RGBA32F: (Y, Cb, Cr, 0) per texel */         \
    FIELD(sampler3D, eigenY)         /* W x H x groups, RGBA32F: eigen-textures 4k..4k+3 */ \
    FIELD(sampler3D, eigenCb)                                                               \
    FIELD(sampler3D, eigenCr)                                                               \
    FIELD(sampler2D, weightsY)       /* groups x images, RGBA32F: F' of image m */          \
    FIELD(sampler2D, weightsCb)                                                             \
    FIELD(sampler2D, weightsCr)                                                             \
    FIELD(sampler3D, depthMaps)      /* W x H x views, RG32F: distance to the first hit     \
                                        (blade or soil) or -1, and the coverage (pyramid) */  \
    FIELD(sampler3D, skyMaps)        /* W x H x views, RGBA32F: (Y, Cb, Cr, 0), sun hidden */ \
    FIELD(sampler2D, depthShares)    /* DEPTH_SHARE_BINS x views, RG32F: knots k, k + 1 */ \
    FIELD(sampler2D, shadowMap)      /* the sun's shadow map (sun.glsl) */

#define TURF_DECLARE_FIELD(type, name) type name;

// The wide oracle keeps the uniforms scalar: it declares these itself
// (raster/wide_shaders.h).
#ifndef TURF_UNIFORM_STRUCTS_DECLARED
struct GrassParams {
    TURF_GRASS_PARAMS(TURF_DECLARE_FIELD)
};

struct LambertParams {
    TURF_LAMBERT_PARAMS(TURF_DECLARE_FIELD)
};
#endif

// The textures as one value (a uniform struct on GL). The wide oracle and the
// precision verdict read the scalar oracle's (raster/wide_shaders.h).
#ifndef TURF_TEXTURE_STRUCT_DECLARED
struct GrassTextures {
    TURF_GRASS_TEXTURES(TURF_DECLARE_FIELD)
};
#endif

// What the grass fragment stage reads: the interpolated varyings and
// gl_FragCoord.z. Fragment replay, `turf trace` and `turf explain` keep it per
// pixel in the capture layout (GrassCapture, four RGBA32F texels); the one
// pack and unpack are packGrassInputs / unpackGrassInputs in grass_inputs.glsl.
struct GrassInputs {
    vec2 uv;          // tile coordinates
    vec3 viewLocal;   // toward the eye, in the local frame (T, B, N)
    vec3 lightLocal;  // toward the sun, in the local frame
    vec3 worldPos;
    vec3 curvature;   // the soil's normal curvature tensor in (T, B), 1/m
    float fragCoordZ;
};

// What it writes.
struct GrassFragment {
    vec4 color;   // linear RGB; alpha 1, or the reached share in fractional coverage's pass 2
    float depth;  // window depth to write
    bool keep;    // false: a silhouette, discard
};

struct GrassCapture {
    vec4 t0;
    vec4 t1;
    vec4 t2;
    vec4 t3;
};
