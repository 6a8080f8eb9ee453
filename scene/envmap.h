// Environment maps in the three layouts of CONVENTIONS.md section 2: lat-long, cube, angular.
// The ground truth treats a map as constant over each texel (nearest texel), so that importance
// sampling and lookup describe the same function exactly.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/enum_names.h"
#include "core/math.h"

namespace iblab {

enum class env_layout { latlong, cube, angular };
inline constexpr std::array env_layout_names = {"latlong", "cube", "angular"};
template <>
inline constexpr auto& enum_names<env_layout> = env_layout_names;

struct envmap {
    env_layout layout = env_layout::latlong;
    int width = 0, height = 0;  // for a cube map: the size of one face
    std::vector<vec3> texels;   // row-major; a cube map holds +X -X +Y -Y +Z -Z one after another
    float rotation_deg = 0;     // about +Y, counter-clockwise seen from above
    std::string file;
    int clamped_texels = 0;  // texels with a negative channel, set to zero when loading

    int texel_count() const { return int(texels.size()); }
};

/// The most texels a map may have: its sampling table picks one with a 24-bit uniform float
/// (8192 x 2048, or 4096 x 4096).
inline constexpr size_t max_env_texels = size_t(1) << 24;

/// Loads a map; `format` is auto, latlong, cube or angular. A cube map is a horizontal cross
/// (4:3) or six files `*_px *_nx *_py *_ny *_pz *_nz` (name the `_px` one). Radiance is scaled
/// by `intensity`. Throws iblab::error for NaN/Inf texels, naming the first.
envmap load_envmap(const std::string& path, const std::string& format = "auto", float intensity = 1,
                   float rotation_deg = 0);

/// The map as an image file holds it: a cube map as a horizontal cross (unused cells black).
struct image;
image envmap_image(const envmap& env);

/// A lat-long map of constant radiance (the furnace).
envmap constant_envmap(vec3 radiance, int width = 8, int height = 4);

/// Direction in the map's own frame for a world direction, and back (the map's rotation).
vec3 map_from_world(const envmap& env, vec3 world_dir);
vec3 world_from_map(const envmap& env, vec3 map_dir);

/// The texel a map-frame direction falls in (nearest texel: the map is constant per texel).
int texel_index(const envmap& env, vec3 map_dir);

/// Radiance arriving from a world direction (travelling opposite to it).
inline vec3 env_radiance(const envmap& env, vec3 world_dir) {
    return env.texels[size_t(texel_index(env, map_from_world(env, world_dir)))];
}

/// Exact solid angle of a texel (steradians). Over all texels it sums to 4 pi.
double texel_solid_angle(const envmap& env, int texel);

/// Maps a point u of the unit square onto the texel's directions (map frame). Empty where the
/// point falls outside the map's image of the sphere (the corners of an angular map).
std::optional<vec3> texel_point_direction(const envmap& env, int texel, vec2 u);

/// d(solid angle) / d(unit-square area) of that mapping at a map-frame direction in the texel:
/// a direction drawn uniformly on the texel's square has the solid-angle pdf 1 / jacobian.
float texel_jacobian(const envmap& env, int texel, vec3 map_dir);

/// Cube map face (+X -X +Y -Y +Z -Z = 0..5) of a direction and its face-plane coordinates
/// (sc / ma, tc / ma in [-1, 1]), by the OpenGL table of CONVENTIONS.md section 2 (ties: x
/// before y before z); and back, for any face-plane point (also beyond the face's edges).
struct cube_coords {
    int face;
    float sc, tc;
};
cube_coords cube_face(vec3 d);
vec3 cube_direction(int face, float sc, float tc);

}  // namespace iblab
