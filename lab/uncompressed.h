// The uncompressed BTF as an asset the shader can render: the baked images
// themselves as eigen-textures, with the identity as weights (the study's
// and the budget's reference for what the PCA loses).
#pragma once

#include "btf/asset.h"

namespace turf {

// The baked images as an asset of their own, without the PCA: mean 0,
// eigen-texture m = image m (in YCbCr), F'(image m) = the m-th unit vector.
// The shader's sum then gives back each image as baked, so a render of it is
// the uncompressed BTF by a path independent of the PCA's basis. Needs the
// images (store_images) and at most kShaderMaxCoefficients of them.
BtfAsset identityAsset(const BtfAsset& asset);

// The most coefficients the shader takes per channel (MAX_GROUPS x 4).
inline constexpr int kShaderMaxCoefficients = 256;

}  // namespace turf
