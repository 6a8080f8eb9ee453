// A scene: world-space triangle meshes with their materials, punctual lights, the camera, the
// film and the environment. Loaded from a scene card (CONVENTIONS.md section 5) or from a
// .gltf/.glb with an environment file.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/camera.h"
#include "scene/envmap.h"
#include "scene/material.h"

namespace iblab {

struct mesh {
    std::string name;
    std::vector<vec3> positions;  // world space
    std::vector<vec3> normals;    // world space, unit; empty: shade with the geometric normal
    std::vector<vec2> uvs;        // TEXCOORD_0; empty when absent
    std::vector<std::array<uint32_t, 3>> triangles;  // counter-clockwise seen from the front
    int material = 0;
    int gltf_mesh = -1, gltf_primitive = -1;  // where it came from (vertices in the file's order)
};

/// KHR_lights_punctual: a directional light gives irradiance `radiance` on a surface facing it;
/// a point light has intensity `radiance` (per steradian). Units are the environment's.
struct punctual_light {
    enum class kind { directional, point };
    kind type = kind::directional;
    vec3 intensity{1};         // colour x intensity
    vec3 position;             // point
    vec3 direction{0, -1, 0};  // directional: the direction the light travels (node's -Z)
};

struct scene {
    std::string source;  // the card or glTF file it came from
    std::vector<mesh> meshes;
    std::vector<material> materials;
    std::vector<texture> textures;
    std::vector<punctual_light> lights;
    iblab::camera camera;
    iblab::film film;
    envmap env;
};

/// What glTF holds, in world space, for the default scene of the file.
struct gltf_content {
    std::vector<mesh> meshes;
    std::vector<material> materials;
    std::vector<texture> textures;
    std::vector<punctual_light> lights;
    std::vector<iblab::camera> cameras;  // by glTF camera index, placed by their nodes
    size_t degenerate_triangles = 0;     // skipped: no area
};

/// Throws iblab::error naming the file and the problem.
gltf_content load_gltf(const std::string& path);

/// How a command asks for a scene: a card, or a glTF with --env; command-line overrides.
struct scene_request {
    std::string path;
    std::string env_file;  // required with a glTF; overrides the card's map file
    std::optional<int> width, height;
};

scene load_scene(const scene_request& request);

/// Axis-aligned bounds (min, max) of a mesh, and of every mesh.
std::array<vec3, 2> mesh_bounds(const mesh& m);
std::array<vec3, 2> scene_bounds(const scene& s);

}  // namespace iblab
