#include "approx/reflection_probe.h"

#include <algorithm>
#include <cmath>

#include "renderer/render.h"

namespace iblab {

envmap render_probe(const scene& s, vec3 centre, int left_out, int face_size, int spp, uint64_t seed) {
    scene around = s;  // the scene as the probe sees it
    if (left_out >= 0) around.meshes.erase(around.meshes.begin() + left_out);
    around.film = {face_size, face_size};
    bvh accel(around);
    envmap probe;
    probe.layout = env_layout::cube;
    probe.width = probe.height = face_size;
    probe.file = s.source + " (probe)";
    probe.texels.resize(size_t(6) * size_t(face_size) * size_t(face_size));
    render_options o;
    o.spp = spp;
    o.seed = seed;
    o.quiet = true;
    for (int face = 0; face < 6; ++face) {
        // a camera whose film is the face: texel (col, row) at sc = 2 (col + 1/2) / N - 1 and
        // tc = 2 (row + 1/2) / N - 1 is the film's pixel (col, row), the direction
        // M + sc S + tc T (cube_direction): right S, up -T, forward M, 90 degrees across
        vec3 m = cube_direction(face, 0, 0), sa = cube_direction(face, 1, 0) - m,
             ta = cube_direction(face, 0, 1) - m;
        around.camera.position = centre;
        around.camera.right = sa;
        around.camera.up = -ta;
        around.camera.forward = m;
        around.camera.yfov = pi / 2;
        image face_image = render(around, accel, o).beauty;
        for (int row = 0; row < face_size; ++row)
            for (int col = 0; col < face_size; ++col)
                probe.texels[size_t((face * face_size + row) * face_size + col)] =
                    vec3(face_image.at(col, row, 0), face_image.at(col, row, 1), face_image.at(col, row, 2));
    }
    return probe;
}

vec3 probe_direction(const probe_geometry& probe, vec3 p, vec3 dir) {
    switch (probe.projection) {
        case probe_projection::none:
        case probe_projection::plain: return dir;
        case probe_projection::box: {
            // the ray leaves the box where the first of its three slabs ends
            float t = INFINITY;
            for (int a = 0; a < 3; ++a)
                if (dir[a] != 0)
                    t = std::min(t, ((dir[a] > 0 ? probe.box[1][a] : probe.box[0][a]) - p[a]) / dir[a]);
            if (!std::isfinite(t) || t <= 0) return dir;  // p outside the box: the plain lookup
            vec3 to = p + dir * t - probe.centre;
            return length(to) > 0 ? normalize(to) : dir;
        }
        case probe_projection::sphere: {
            // |p + t dir - c| = r, the root ahead of p
            vec3 far{std::max(probe.centre.x - probe.box[0].x, probe.box[1].x - probe.centre.x),
                     std::max(probe.centre.y - probe.box[0].y, probe.box[1].y - probe.centre.y),
                     std::max(probe.centre.z - probe.box[0].z, probe.box[1].z - probe.centre.z)};
            float r = length(far);
            vec3 o = p - probe.centre;
            float b = dot(o, dir), c = dot(o, o) - r * r, disc = b * b - c;
            if (disc < 0) return dir;
            float t = -b + std::sqrt(disc);
            if (t <= 0) return dir;
            vec3 to = o + dir * t;
            return length(to) > 0 ? normalize(to) : dir;
        }
    }
    return dir;
}

vec3 mesh_centre(const mesh& m) {
    auto [lo, hi] = mesh_bounds(m);
    return (lo + hi) * 0.5f;
}

bool is_flat(const mesh& m) {
    auto [lo, hi] = mesh_bounds(m);
    vec3 side = hi - lo;
    float largest = std::max({side.x, side.y, side.z}), smallest = std::min({side.x, side.y, side.z});
    return smallest <= 1e-3f * largest;
}

}  // namespace iblab
