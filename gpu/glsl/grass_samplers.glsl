// The grass stage's uniforms: the parameters and the textures
// (TURF_GRASS_TEXTURES, shaders/interface.glsl; units set by name,
// "u_textures.mean" and so on).
uniform GrassParams u_grass;
uniform GrassTextures u_textures;

GrassFragment shadeGrass(GrassInputs inputs) {
    return grassFragment(inputs, u_grass, u_textures);
}

GrassSteps shadeGrassSteps(GrassInputs inputs) {
    return grassSteps(inputs, u_grass, u_textures);
}
