// `iblab study --references-from DIR`: the study's path halves are the farm's merged renders (a
// real plan run by the local engine with the iblab under test), checked to be of the very scene.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/image.h"
#include "farm/local_engine.h"
#include "farm/plan.h"
#include "study/study.h"
#include "tests/temp_files.h"
#include "tests/test_scenes.h"

namespace fs = std::filesystem;

namespace iblab {
namespace {

using nlohmann::json;
using testing::temp_dir;

// The default scene on a tiny film, under the test map reduced to 64 x 32.
std::string write_card(const temp_dir& dir, const std::string& name) {
    std::string card = dir.file(name);
    if (!fs::exists(dir.file("sky.exr"))) testing::write_small_sunrise(dir.file("sky.exr"));
    std::ofstream(card) << json{{"gltf", std::string(IBLAB_SCENES) + "/default.glb"},
                                {"environment", {{"file", dir.file("sky.exr")}}},
                                {"film", {{"width", 24}, {"height", 16}}}}
                               .dump();
    return card;
}

struct farm_fixture {
    temp_dir dir;
    std::string card = write_card(dir, "tiny.json"), refs = dir.file("refs");
    farm_plan plan;
    farm_fixture() {
        plan_options o;
        o.cards = {card};
        o.spp = 64;
        o.shards = 2;
        o.output_dir = refs;
        o.iblab_binary = IBLAB_BINARY;
        farm_plan_command(o);
        plan = read_plan(refs);
        local_run_result run = run_local(plan, {});
        EXPECT_TRUE(run.failures.empty());
    }
    study_options options() const {
        study_options o;
        o.cards = {card};
        o.reference.farm_plan = refs;
        o.reference.direct_spp = 4;
        o.reference.cache_dir = dir.file("cache");
        o.frame_repeats = 1;
        o.sweeps = study_sweep_size::none;
        return o;
    }
};

TEST(study_farm, the_halves_are_the_farms_merged_renders) {
    farm_fixture f;
    study_result r = run_study(f.options());
    ASSERT_EQ(r.scenes.size(), 1u);
    const study_reference& ref = r.scenes[0].reference;
    ASSERT_EQ(ref.farm_halves.size(), 2u);
    EXPECT_EQ(ref.farm_halves[0], f.plan.scenes[0].halves[0].output);
    // bit for bit the merged files, not a render of their own
    EXPECT_EQ(ref.half_a.data, read_image(f.plan.scenes[0].halves[0].output).data);
    EXPECT_EQ(ref.half_b.data, read_image(f.plan.scenes[0].halves[1].output).data);
    EXPECT_NE(ref.half_a.data, ref.half_b.data);  // two seeds
    EXPECT_EQ(ref.spp_per_half, 64);
    EXPECT_GT(ref.seconds, 0);
    EXPECT_EQ(ref.noise_target, 0);
    // the ladder stops at a sixteenth of the farm's spp (1 and 4 spp of 64)
    ASSERT_EQ(ref.ladder.size(), 2u);
    EXPECT_EQ(ref.ladder.back().spp, 4);
    json j = to_json(r)["scenes"][0]["reference"]["source"];
    EXPECT_EQ(j["kind"], "farm");
    EXPECT_EQ(j["halves"].size(), 2u);

    // a second study reuses the cache; a farm rerun with other samples changes the key
    EXPECT_TRUE(run_study(f.options()).scenes[0].reference.cached);
    image changed = ref.half_a;
    changed.data[0] += 1;
    write_exr(f.plan.scenes[0].halves[0].output, {{"", &changed}});
    study_result again = run_study(f.options());
    EXPECT_FALSE(again.scenes[0].reference.cached);
    EXPECT_EQ(again.scenes[0].reference.half_a.data, changed.data);
}

std::string study_error(const study_options& o) {
    try {
        run_study(o);
    } catch (const error& e) {
        return e.what();
    }
    return "no error";
}

TEST(study_farm, refuses_what_the_farm_did_not_render_for_it) {
    farm_fixture f;
    // another film than the farm's
    study_options other_film = f.options();
    other_film.width = 32;
    std::string why = study_error(other_film);
    EXPECT_NE(why.find("film"), std::string::npos) << why;
    EXPECT_NE(why.find(f.plan.scenes[0].halves[0].output), std::string::npos) << why;
    // another depth than the farm's
    study_options other_depth = f.options();
    other_depth.reference.max_depth = 3;
    why = study_error(other_depth);
    EXPECT_NE(why.find("max_depth"), std::string::npos) << why;
    // a card the plan does not have
    study_options stranger = f.options();
    stranger.cards = {write_card(f.dir, "other.json")};
    why = study_error(stranger);
    EXPECT_NE(why.find("no scene of the plan"), std::string::npos) << why;
    // a half the farm has not merged yet
    fs::remove(f.plan.scenes[0].halves[1].output);
    why = study_error(f.options());
    EXPECT_NE(why.find("not ready"), std::string::npos) << why;
    EXPECT_NE(why.find("iblab farm status"), std::string::npos) << why;
}

}  // namespace
}  // namespace iblab
