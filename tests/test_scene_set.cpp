// Every scene card in scenes/ loads and renders (tiny, few samples) to finite pixels, and the
// set covers what issue 8 asks of it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "renderer/bvh.h"
#include "renderer/render.h"
#include "scene/scene.h"

namespace iblab {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> scene_cards() {
    std::vector<std::string> cards;
    for (const auto& entry : fs::directory_iterator(IBLAB_SCENES))
        if (entry.path().extension() == ".json") cards.push_back(entry.path().string());
    std::sort(cards.begin(), cards.end());
    return cards;
}

TEST(scene_set, every_card_renders_to_finite_pixels) {
    std::vector<std::string> cards = scene_cards();
    ASSERT_GE(cards.size(), size_t(12));
    for (const std::string& card : cards) {
        SCOPED_TRACE(card);
        scene_request request;
        request.path = card;
        request.width = 32;
        request.height = 24;
        scene s = load_scene(request);
        bvh accel(s);
        render_options options;
        options.spp = 2;
        options.threads = 2;
        options.quiet = true;
        options.aovs = {aov_kind::material_id};
        render_result r = render(s, accel, options);
        EXPECT_EQ(r.nonfinite_samples, 0u);
        double sum = 0;
        for (float v : r.beauty.data) {
            ASSERT_TRUE(std::isfinite(v));
            sum += double(v);
        }
        EXPECT_GT(sum, 0);
        // the camera sees an object, not only the environment
        size_t object_pixels = 0;
        for (float id : r.layers.at(0).second.data) object_pixels += id != id_background;
        EXPECT_GT(object_pixels, size_t(32 * 24 / 10));
    }
}

// The techniques of issue 8, section 6, each with a scene whose materials call for it.
TEST(scene_set, covers_every_technique) {
    auto types_of = [](const std::string& name) {
        scene_request request;
        request.path = std::string(IBLAB_SCENES) + "/" + name + ".json";
        std::vector<material_type> types;
        for (const material& m : load_scene(request).materials) types.push_back(m.type);
        return types;
    };
    auto has = [](const std::vector<material_type>& types, material_type t) {
        return std::find(types.begin(), types.end(), t) != types.end();
    };
    for (const char* name : {"diffuse_sunlit", "diffuse_overcast", "thin_geometry"})
        EXPECT_TRUE(has(types_of(name), material_type::lambertian)) << name;
    for (const char* name : {"mirror_sphere", "mirror_suzanne"})
        EXPECT_TRUE(has(types_of(name), material_type::mirror)) << name;
    EXPECT_EQ(types_of("mirror_sphere").size(), size_t(1));  // alone in the environment
    for (const char* name : {"glass_sphere", "glass_bunny", "dispersive_glass"})
        EXPECT_TRUE(has(types_of(name), material_type::dielectric)) << name;
    EXPECT_TRUE(has(types_of("glossy_metal"), material_type::glossy));

    scene_request request;
    request.path = std::string(IBLAB_SCENES) + "/dispersive_glass.json";
    bool dispersive = false;
    for (const material& m : load_scene(request).materials) dispersive |= m.abbe > 0;
    EXPECT_TRUE(dispersive);
}

}  // namespace
}  // namespace iblab
