// Ambient occlusion per vertex, as the lecture precomputes it: cosine-weighted rays from just
// above each vertex, the whole scene as occluder, the fraction that escapes (CONVENTIONS.md
// section 3: a = (1 / pi) integral of V max(0, w.n) dw). `iblab bake-ao` stores it as the glTF
// vertex attribute _AO.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "renderer/bvh.h"

namespace iblab {

struct ao_bake_options {
    int rays = 1024;
    float max_distance = INFINITY;
    uint64_t seed = 0;
};

/// A mesh's vertex normals, or the area-weighted face normals where it has none.
std::vector<vec3> vertex_normals(const mesh& m);

/// AO at every vertex of s.meshes[mesh], about its vertex normal (the area-weighted face
/// normals where the mesh has none). Rays leave the vertex along its normal by an offset that
/// scales with the mesh's size. Deterministic for a seed, whatever the thread count.
std::vector<float> bake_vertex_ao(const scene& s, const bvh& accel, int mesh, const ao_bake_options& options);

/// `iblab bake-ao IN -o OUT.glb`: writes a copy of the glTF with _AO (a float per vertex) on
/// every triangle primitive, baked at the primitive's first placement in the default scene,
/// and OUT.json (rays, seconds, rays per second).
void bake_ao_command(const std::string& input, const std::string& output, const ao_bake_options& options);

}  // namespace iblab
