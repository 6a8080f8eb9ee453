// Materials of CONVENTIONS.md section 4: only what the lecture's scenes need.
#pragma once

#include <string>
#include <vector>

#include "core/enum_names.h"
#include "core/math.h"

namespace iblab {

enum class material_type { lambertian, mirror, dielectric, glossy };
inline constexpr std::array material_type_names = {"lambertian", "mirror", "dielectric", "glossy"};
template <>
inline constexpr auto& enum_names<material_type> = material_type_names;

struct material {
    std::string name;
    material_type type = material_type::lambertian;
    vec3 base_color{0.8f};  // albedo, mirror or glossy reflectance, glass transmission tint
    int base_color_texture = -1;
    float ior = 1.5f;
    float abbe = 0;   // Abbe number; 0: no dispersion
    float alpha = 0;  // glossy: GGX alpha = roughness^2
};

/// A base colour texture, decoded to linear RGB, sampled bilinearly with glTF's wrap modes.
struct texture {
    enum class wrap { repeat, clamp, mirrored_repeat };
    int width = 0, height = 0;
    std::vector<vec3> texels;
    wrap wrap_s = wrap::repeat, wrap_t = wrap::repeat;
    bool nearest = false;
};

vec3 sample_texture(const texture& tex, vec2 uv);

inline bool is_delta(const material& m) {
    return m.type == material_type::mirror || m.type == material_type::dielectric;
}

}  // namespace iblab
