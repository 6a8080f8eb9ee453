#include "scene/material.h"

#include <algorithm>
#include <cmath>

namespace iblab {

namespace {

int wrap_index(int i, int n, texture::wrap mode) {
    switch (mode) {
        case texture::wrap::repeat: return ((i % n) + n) % n;
        case texture::wrap::clamp: return std::clamp(i, 0, n - 1);
        case texture::wrap::mirrored_repeat: {
            int period = 2 * n, k = ((i % period) + period) % period;
            return k < n ? k : period - 1 - k;
        }
    }
    return 0;
}

}  // namespace

vec3 sample_texture(const texture& tex, vec2 uv) {
    // glTF: uv (0, 0) is the top-left of the image; texel centres at half-integers.
    float x = uv.x * float(tex.width) - 0.5f, y = uv.y * float(tex.height) - 0.5f;
    auto texel = [&](int i, int j) {
        return tex.texels[size_t(wrap_index(j, tex.height, tex.wrap_t)) * size_t(tex.width) +
                          size_t(wrap_index(i, tex.width, tex.wrap_s))];
    };
    if (tex.nearest) return texel(int(std::floor(x + 0.5f)), int(std::floor(y + 0.5f)));
    int i = int(std::floor(x)), j = int(std::floor(y));
    float fx = x - float(i), fy = y - float(j);
    return lerp(lerp(texel(i, j), texel(i + 1, j), fx), lerp(texel(i, j + 1), texel(i + 1, j + 1), fx), fy);
}

}  // namespace iblab
