// Scenes built in code for the analytic tests.
#pragma once

#include <memory>

#include "approx/approx_render.h"
#include "core/image.h"
#include "renderer/bvh.h"
#include "renderer/integrator.h"
#include "scene/scene.h"

namespace iblab::testing {

/// UV sphere; `smooth` gives it vertex normals, otherwise it is shaded flat (a convex polyhedron).
mesh make_sphere(vec3 centre, float radius, int segments, int rings, bool smooth, int material);

/// Square of side `size` centred at `centre`, facing `normal`.
mesh make_quad(vec3 centre, vec3 normal, float size, int material);

/// A scene with the given meshes and materials, a camera and film, lit by `env`.
scene make_scene(std::vector<mesh> meshes, std::vector<material> materials, envmap env, camera cam, int width,
                 int height);

/// A lat-long map of L(w) = a + b w.y, each texel holding the exact mean of L over it (y is
/// uniform in z = cos(theta) within a row): E(n) = pi (a + b n.y / 3).
envmap linear_envmap(float a, float b, int width = 256, int height = 128);

/// The image box-filtered down to `width` (its width a multiple of it; the height follows).
image box_reduced(const image& img, int width);

/// The test map (tests/data/sunrise.exr) box-filtered to 64 x 32 and written to `path`: a real
/// map small enough for a study on a tiny film.
void write_small_sunrise(const std::string& path);

/// A scene with its BVH and the ground truth's render of it (`integrator`, spp), its material ids.
struct measured_scene {
    scene s;
    std::unique_ptr<bvh> accel;
    image truth, material_id;
};
measured_scene with_truth(scene s, int spp, integrator_type integrator);

/// relMSE over the pixels wholly of `material` of the approximation's render against the truth.
double approx_relmse(const measured_scene& m, const approx_options& o, int material);

material lambertian(vec3 albedo);
material mirror(vec3 reflectance = vec3(1));
material glass(float ior = 1.5f, float abbe = 0);
material glossy(vec3 reflectance, float roughness);

}  // namespace iblab::testing
