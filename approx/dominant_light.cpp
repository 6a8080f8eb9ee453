#include "approx/dominant_light.h"

#include <algorithm>

namespace iblab {

light_split split_dominant_light(const envmap& env) {
    light_split out{{}, env};
    float brightest = 0;
    for (vec3 t : env.texels) brightest = std::max(brightest, luminance(t));
    if (brightest <= 0) return out;
    const float threshold = brightest / 10;
    double solid_angle = 0, total_flux = 0, cut_flux = 0;
    std::vector<int> bright;
    for (int t = 0; t < env.texel_count(); ++t) {
        double omega = texel_solid_angle(env, t);
        float lum = luminance(env.texels[size_t(t)]);
        total_flux += double(lum) * omega;
        if (lum >= threshold) {
            bright.push_back(t);
            solid_angle += omega;
        }
    }
    if (solid_angle > max_dominant_solid_angle && bright.size() > 4) return out;
    vec3 irradiance, direction;
    for (int t : bright) {
        vec3& texel = out.rest.texels[size_t(t)];
        float lum = luminance(texel);
        vec3 cut = texel * (1 - threshold / lum);
        texel = texel - cut;
        double omega = texel_solid_angle(env, t);
        irradiance += cut * float(omega);
        std::optional<vec3> d = texel_point_direction(env, t, {0.5f, 0.5f});
        if (d) direction += world_from_map(env, *d) * (luminance(cut) * float(omega));
        cut_flux += double(luminance(cut)) * omega;
    }
    if (length(direction) == 0) return {{}, env};
    out.light = {true,        normalize(direction),  irradiance,
                 solid_angle, cut_flux / total_flux, int(bright.size())};
    return out;
}

}  // namespace iblab
