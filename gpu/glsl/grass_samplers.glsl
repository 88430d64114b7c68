// The grass textures, as uniforms (layouts in shaders/grass.glsl).
uniform GrassParams u_grass;
uniform isampler2D u_viewTopology;
uniform sampler2D u_viewPoints;
uniform isampler2D u_lightTopology;
uniform sampler2D u_lightPoints;
uniform sampler2D u_mean;
uniform sampler3D u_eigenY;
uniform sampler3D u_eigenCb;
uniform sampler3D u_eigenCr;
uniform sampler2D u_weightsY;
uniform sampler2D u_weightsCb;
uniform sampler2D u_weightsCr;
uniform sampler3D u_depthMaps;
uniform sampler3D u_skyMaps;
uniform sampler2D u_shadowMap;

GrassFragment shadeGrass(GrassInputs inputs) {
    return grassFragment(inputs, u_grass, u_viewTopology,
                         u_viewPoints, u_lightTopology, u_lightPoints, u_mean, u_eigenY, u_eigenCb,
                         u_eigenCr, u_weightsY, u_weightsCb, u_weightsCr, u_depthMaps, u_skyMaps,
                         u_shadowMap);
}

GrassSteps shadeGrassSteps(GrassInputs inputs) {
    return grassSteps(inputs, u_grass, u_viewTopology, u_viewPoints, u_lightTopology, u_lightPoints, u_mean,
                      u_eigenY, u_eigenCb, u_eigenCr, u_weightsY, u_weightsCb, u_weightsCr, u_depthMaps,
                      u_skyMaps, u_shadowMap);
}
