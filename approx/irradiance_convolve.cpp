#include "approx/irradiance_convolve.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <vector>

namespace iblab {

namespace {

// Every non-black source texel as a world direction (its centre) and its radiance times its
// solid angle, in arrays the inner loop streams through.
struct weighted_texels {
    std::vector<float> x, y, z, r, g, b;

    explicit weighted_texels(const envmap& env) {
        for (int texel = 0; texel < env.texel_count(); ++texel) {
            vec3 L = env.texels[size_t(texel)];
            auto d = texel_point_direction(env, texel, {0.5f, 0.5f});
            if (is_black(L) || !d) continue;
            vec3 w = world_from_map(env, *d);
            vec3 weighted = L * float(texel_solid_angle(env, texel));
            x.push_back(w.x), y.push_back(w.y), z.push_back(w.z);
            r.push_back(weighted.x), g.push_back(weighted.y), b.push_back(weighted.z);
        }
    }

    vec3 irradiance(vec3 n) const {
        float er = 0, eg = 0, eb = 0;
        for (size_t i = 0; i < x.size(); ++i) {
            float c = std::max(0.0f, x[i] * n.x + y[i] * n.y + z[i] * n.z);
            er += c * r[i];
            eg += c * g[i];
            eb += c * b[i];
        }
        return {er, eg, eb};
    }
};

}  // namespace

vec3 convolved_irradiance(const envmap& source, vec3 n) {
    return weighted_texels(source).irradiance(n);
}

envmap convolve_irradiance(const envmap& source, int width, int height) {
    weighted_texels texels(source);
    envmap out = constant_envmap(vec3(0), width, height);
    out.file = source.file + " (convolved)";
    tbb::parallel_for(tbb::blocked_range<int>(0, width * height), [&](const tbb::blocked_range<int>& range) {
        for (int texel = range.begin(); texel != range.end(); ++texel)
            out.texels[size_t(texel)] = texels.irradiance(*texel_point_direction(out, texel, {0.5f, 0.5f}));
    });
    return out;
}

}  // namespace iblab
