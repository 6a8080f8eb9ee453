#include "tests/test_scenes.h"

#include <string>

#include "compare/metrics.h"
#include "renderer/render.h"
#include "study/study_reference.h"

namespace iblab::testing {

mesh make_sphere(vec3 centre, float radius, int segments, int rings, bool smooth, int material) {
    mesh m;
    m.name = "sphere";
    m.material = material;
    for (int r = 0; r <= rings; ++r)
        for (int s = 0; s <= segments; ++s) {
            float theta = pi * float(r) / float(rings), phi = 2 * pi * float(s) / float(segments);
            vec3 n{std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)};
            m.positions.push_back(centre + n * radius);
            if (smooth) m.normals.push_back(n);
        }
    auto index = [&](int r, int s) { return uint32_t(r * (segments + 1) + s); };
    for (int r = 0; r < rings; ++r)
        for (int s = 0; s < segments; ++s) {
            // counter-clockwise seen from outside
            if (r > 0) m.triangles.push_back({index(r, s), index(r, s + 1), index(r + 1, s)});
            if (r < rings - 1) m.triangles.push_back({index(r, s + 1), index(r + 1, s + 1), index(r + 1, s)});
        }
    return m;
}

mesh make_quad(vec3 centre, vec3 normal, float size, int material) {
    frame f = frame::from_normal(normalize(normal));
    mesh m;
    m.name = "quad";
    m.material = material;
    float h = size / 2;
    for (auto [a, b] : {std::pair{-h, -h}, {h, -h}, {h, h}, {-h, h}})
        m.positions.push_back(centre + f.s * a + f.t * b);
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    return m;
}

scene make_scene(std::vector<mesh> meshes, std::vector<material> materials, envmap env, camera cam, int width,
                 int height) {
    scene s;
    s.source = "test";
    s.meshes = std::move(meshes);
    s.materials = std::move(materials);
    s.env = std::move(env);
    s.camera = cam;
    s.film = {width, height};
    return s;
}

envmap linear_envmap(float a, float b, int width, int height) {
    envmap env = constant_envmap(vec3(1), width, height);
    for (int row = 0; row < height; ++row) {
        float y0 = std::cos(pi * float(row) / float(height)),
              y1 = std::cos(pi * float(row + 1) / float(height));
        for (int col = 0; col < width; ++col)
            env.texels[size_t(row * width + col)] = vec3(a + b * (y0 + y1) / 2);
    }
    return env;
}

image box_reduced(const image& img, int width) {
    const int k = img.width / width;
    image small(width, img.height / k, img.channels);
    for (int y = 0; y < small.height * k; ++y)
        for (int x = 0; x < width * k; ++x)
            for (int c = 0; c < img.channels; ++c)
                small.at(x / k, y / k, c) += img.at(x, y, c) / float(k * k);
    return small;
}

void write_small_sunrise(const std::string& path) {
    image small = box_reduced(read_image(std::string(IBLAB_TEST_DATA) + "/sunrise.exr"), 64);
    write_exr(path, {{"", &small}});
}

measured_scene with_truth(scene s, int spp, integrator_type integrator) {
    measured_scene m{std::move(s), nullptr, {}, {}};
    m.accel = std::make_unique<bvh>(m.s);
    render_options gt;
    gt.integrator = integrator;
    gt.spp = spp;
    gt.quiet = true;
    gt.aovs = {aov_kind::material_id};
    render_result r = render(m.s, *m.accel, gt);
    m.truth = r.beauty;
    m.material_id = r.layers[0].second;
    return m;
}

double approx_relmse(const measured_scene& m, const approx_options& o, int material) {
    image img = render_approx(m.s, *m.accel, o).beauty;
    return errors_over(img, m.truth, material_mask(m.material_id, material), -1).relmse;
}

material lambertian(vec3 albedo) {
    material m;
    m.base_color = albedo;
    return m;
}

material mirror(vec3 reflectance) {
    material m;
    m.type = material_type::mirror;
    m.base_color = reflectance;
    return m;
}

material glass(float ior, float abbe) {
    material m;
    m.type = material_type::dielectric;
    m.base_color = vec3(1);
    m.ior = ior;
    m.abbe = abbe;
    return m;
}

material glossy(vec3 reflectance, float roughness) {
    material m;
    m.type = material_type::glossy;
    m.base_color = reflectance;
    m.alpha = roughness * roughness;
    return m;
}

}  // namespace iblab::testing
