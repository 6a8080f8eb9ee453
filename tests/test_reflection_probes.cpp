// Local reflection probes (approx_options::probes): a mirror beside a coloured wall, where the
// probe shows the wall and the environment at infinity the map, and a mirror off the centre of a
// room, where the box projection corrects the plain probe's parallax; the probe's own texels
// against the path tracer's camera looking the same way.
#include <gtest/gtest.h>

#include "approx/approx_render.h"
#include "approx/reflection_probe.h"
#include "renderer/render.h"
#include "study/study_reference.h"
#include "tests/temp_files.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

using testing::measured_scene;

TEST(reflection_probes, a_probe_face_is_what_a_camera_sees_looking_along_its_axis) {
    // the +Z face of a probe at the origin is the path tracer's 90-degree view down +Z (its film's
    // x along the face's s axis, y along t): texel for texel, the same value a pinhole renders
    scene s = testing::make_scene({testing::make_quad({0.3f, -0.2f, 2}, {0, 0, -1}, 1.5f, 0)},
                                  {testing::lambertian({0.8f, 0.4f, 0.2f})}, constant_envmap(vec3(1)),
                                  look_at({0, 0, 0}, {0, 0, 1}, {0, 1, 0}, 1), 8, 8);
    envmap probe = render_probe(s, {0, 0, 0}, -1, 8, 64, 3);
    ASSERT_EQ(probe.layout, env_layout::cube);
    ASSERT_EQ(probe.texels.size(), 6u * 64);
    // the quad, lower right of the +Z face as seen from the centre (sc = x / z, tc = -y / z)
    int face = 4;
    for (int row = 0; row < 8; ++row)
        for (int col = 0; col < 8; ++col) {
            vec3 d = normalize(cube_direction(face, 2 * (col + 0.5f) / 8 - 1, 2 * (row + 0.5f) / 8 - 1));
            // where that texel's centre direction meets the quad's plane z = 2
            vec3 q = d * (2 / d.z);
            bool on_quad = std::abs(q.x - 0.3f) < 0.75f && std::abs(q.y + 0.2f) < 0.75f;
            float value = probe.texels[size_t((face * 8 + row) * 8 + col)].y;
            bool near_edge = std::abs(std::abs(q.x - 0.3f) - 0.75f) < 0.3f ||
                             std::abs(std::abs(q.y + 0.2f) - 0.75f) < 0.3f;
            if (near_edge) continue;  // a texel the quad's edge crosses
            if (on_quad)
                EXPECT_NEAR(value, 0.4f, 0.03f) << col << " " << row;  // albedo x E / pi, E = pi
            else
                EXPECT_NEAR(value, 1.0f, 1e-5f) << col << " " << row;
        }
}

TEST(reflection_probes, a_mirror_beside_a_coloured_wall_sees_the_wall_in_its_probe) {
    testing::temp_dir dir;
    std::string map = (dir.path / "sunrise.exr").string();
    testing::write_small_sunrise(map);
    scene s =
        testing::make_scene({testing::make_sphere({0, 0, 0}, 0.3f, 96, 48, true, 0),
                             testing::make_quad({-2, 0, 0}, {1, 0, 0}, 8, 1)},
                            {testing::mirror(), testing::lambertian({0.1f, 0.7f, 0.2f})}, load_envmap(map),
                            look_at({0.8f, 0.3f, 2.5f}, {0, 0, 0}, {0, 1, 0}, 0.4f), 64, 64);
    measured_scene m = testing::with_truth(std::move(s), 1024, integrator_type::path);
    approx_options o;
    o.spp = 16;  // at 4 the map's fine detail aliases: 0.013 of the probe's 0.024 without the wall
    double at_infinity = testing::approx_relmse(m, o, 0);
    o.probes = {probe_projection::plain, false, 64, 256};
    double plain = testing::approx_relmse(m, o, 0);
    EXPECT_LT(plain, at_infinity / 10) << at_infinity << " " << plain;
}

TEST(reflection_probes, box_projection_takes_the_parallax_out_of_a_mirror_off_the_rooms_centre) {
    // an open-topped room of four coloured walls and a grey floor under L = 1, a large mirror sphere
    // near one wall, above the floor: its probe at its centre sees the walls from there, the box projection
    // looks each reflected ray's wall point up where the probe saw it
    std::vector<mesh> meshes{testing::make_sphere({0.45f, -0.2f, 0.1f}, 0.45f, 96, 48, true, 0),
                             testing::make_quad({0, -1, 0}, {0, 1, 0}, 2, 1),
                             testing::make_quad({1, 0, 0}, {-1, 0, 0}, 2, 2),
                             testing::make_quad({-1, 0, 0}, {1, 0, 0}, 2, 3),
                             testing::make_quad({0, 0, 1}, {0, 0, -1}, 2, 4),
                             testing::make_quad({0, 0, -1}, {0, 0, 1}, 2, 5)};
    std::vector<material> materials{testing::mirror(),
                                    testing::lambertian(vec3(0.5f)),
                                    testing::lambertian({0.8f, 0.1f, 0.1f}),
                                    testing::lambertian({0.1f, 0.8f, 0.1f}),
                                    testing::lambertian({0.1f, 0.1f, 0.8f}),
                                    testing::lambertian({0.8f, 0.8f, 0.1f})};
    scene s =
        testing::make_scene(std::move(meshes), std::move(materials), constant_envmap(vec3(1)),
                            look_at({-0.5f, 0.4f, 0.9f}, {0.45f, -0.2f, 0.1f}, {0, 1, 0}, 0.8f), 64, 64);
    measured_scene m = testing::with_truth(std::move(s), 512, integrator_type::path);
    approx_options o;
    o.spp = 16;
    o.probes = {probe_projection::plain, false, 64, 128};  // at 32 texels the walls' edges blur: 0.015
    double plain = testing::approx_relmse(m, o, 0);
    o.probes.projection = probe_projection::box;
    double box = testing::approx_relmse(m, o, 0);
    EXPECT_LT(box, plain / 10) << plain << " " << box;
}

TEST(reflection_probes, a_diffuse_ball_takes_the_floors_bounce_from_its_probes_sh) {
    // a white ball over a red floor under L = 1 from above and 0 below: the map's SH lights the
    // ball's underside with nothing, the truth with the floor's red; SH9 of a probe at the ball's
    // centre (the ball left out) holds the floor. The floor is flat and keeps the map's SH.
    envmap sky = constant_envmap(vec3(0), 64, 32);
    for (int t = 0; t < sky.texel_count() / 2; ++t) sky.texels[size_t(t)] = vec3(1);
    scene s = testing::make_scene({testing::make_sphere({0, 0.6f, 0}, 0.4f, 96, 48, true, 0),
                                   testing::make_quad({0, 0, 0}, {0, 1, 0}, 12, 1)},
                                  {testing::lambertian(vec3(0.8f)), testing::lambertian({0.8f, 0.2f, 0.1f})},
                                  sky, look_at({0, 0.45f, 2}, {0, 0.5f, 0}, {0, 1, 0}, 0.6f), 64, 64);
    measured_scene m = testing::with_truth(std::move(s), 512, integrator_type::path);
    approx_options o;
    o.spp = 4;
    o.ao = ao_source::none;
    image map_sh = render_approx(m.s, *m.accel, o).beauty;
    double from_map = testing::approx_relmse(m, o, 0);
    o.probes = {probe_projection::none, true, 32, 128};
    image probe_sh = render_approx(m.s, *m.accel, o).beauty;
    double from_probe = testing::approx_relmse(m, o, 0);
    EXPECT_LT(from_probe, from_map / 3) << from_map << " " << from_probe;
    pixel_mask floor = material_mask(m.material_id, 1);
    size_t floor_pixels = 0;
    for (size_t i = 0; i < floor.size(); ++i)
        if (floor[i]) {
            ++floor_pixels;
            for (int c = 0; c < 3; ++c)
                ASSERT_EQ(probe_sh.data[i * 3 + size_t(c)], map_sh.data[i * 3 + size_t(c)]);
        }
    EXPECT_GT(floor_pixels, 100u);
}

}  // namespace
}  // namespace iblab
