// Local reflection probes, as engines place reflection captures (Lagarde and Zanuttini 2012,
// "Local image-based lighting with parallax-corrected cubemaps"): a cube map of what the ground
// truth's path tracer sees from a point, the object it serves left out, looked up with the
// direction alone (plain), or with the direction towards where the reflected ray leaves a proxy of
// the surroundings: an axis-aligned box (the scene's bounds) or a sphere about the probe.
#pragma once

#include <array>
#include <cstdint>

#include "core/enum_names.h"
#include "scene/envmap.h"
#include "scene/scene.h"

namespace iblab {

enum class probe_projection { none, plain, box, sphere };
inline constexpr std::array probe_projection_names = {"none", "plain", "box", "sphere"};
template <>
inline constexpr auto& enum_names<probe_projection> = probe_projection_names;

struct probe_settings {
    probe_projection projection = probe_projection::none;  // of mirror, glossy and glass meshes
    bool diffuse = false;  // Lambertian meshes: 9-term SH irradiance from a probe at their centre
    int face_size = 64;    // texels across a cube face
    int spp = 64;          // the path tracer's samples per texel
};

/// Where a probe stands and the proxy its lookups are corrected with.
struct probe_geometry {
    probe_projection projection = probe_projection::plain;
    vec3 centre;
    std::array<vec3, 2> box;  // the proxy box (min, max); the sphere's radius reaches its far corner
};

/// The cube map (faces of face_size, CONVENTIONS.md section 2's layout) of the radiance the path
/// tracer sees from `centre`, with mesh `left_out` taken out of the scene (-1: none).
envmap render_probe(const scene& s, vec3 centre, int left_out, int face_size, int spp, uint64_t seed);

/// The direction to look the probe up with, for a ray from p (inside the proxy) along unit dir:
/// dir itself (plain), or the direction from the probe's centre to where the ray leaves the box
/// (box) or the sphere (sphere).
vec3 probe_direction(const probe_geometry& probe, vec3 p, vec3 dir);

/// The centre of a mesh's bounding box.
vec3 mesh_centre(const mesh& m);

/// Whether the mesh's bounding box is flat: thinner along an axis than a thousandth of its largest
/// side.
bool is_flat(const mesh& m);

}  // namespace iblab
