// The study engine: a small study end to end, and the decomposition where it is exact.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <tuple>

#include "study/study.h"
#include "tests/temp_files.h"
#include "tests/test_scenes.h"

namespace iblab {
namespace {

using nlohmann::json;

// Every number in a JSON tree is finite, and every null has its "<name>_note".
void expect_finite(const json& j, const std::string& where) {
    if (j.is_number()) {
        EXPECT_TRUE(std::isfinite(j.get<double>())) << where;
    } else if (j.is_object()) {
        for (auto it = j.begin(); it != j.end(); ++it) {
            if (it.value().is_null()) {
                EXPECT_TRUE(j.contains(it.key() + "_note") || it.key() == "closest" ||
                            it.key() == "noise_target" || it.key() == "time_budget")
                    << where << "." << it.key() << " is null without a note";
            }
            expect_finite(it.value(), where + "." + it.key());
        }
    } else if (j.is_array()) {
        for (size_t i = 0; i < j.size(); ++i) expect_finite(j[i], where + "[" + std::to_string(i) + "]");
    }
}

study_options small_options(const testing::temp_dir& dir) {
    study_options o;
    o.reference.time_budget = 3;
    o.reference.direct_spp = 8;
    o.reference.cache_dir = dir.file("cache");
    o.frame_repeats = 1;
    o.sweeps = study_sweep_size::none;  // the sweeps of a study: tests/test_study_sweeps.cpp
    return o;
}

TEST(study, a_small_study_end_to_end) {
    testing::temp_dir dir;
    // the default scene's five materials on a tiny film, under the test map box-reduced to 64 x 32
    testing::write_small_sunrise(dir.file("sky.exr"));
    std::string card = dir.file("tiny.json");
    std::ofstream(card) << json{{"gltf", std::string(IBLAB_SCENES) + "/default.glb"},
                                {"environment", {{"file", dir.file("sky.exr")}}},
                                {"film", {{"width", 32}, {"height", 24}}}}
                               .dump();
    study_options o = small_options(dir);
    o.cards = {card};
    study_result r = run_study(o);
    ASSERT_EQ(r.scenes.size(), 1u);
    const scene_study& s = r.scenes[0];
    EXPECT_FALSE(s.reference.cached);
    json j = to_json(r);
    expect_finite(j, "results");
    EXPECT_EQ(j["schema_version"], 1);

    // every row present: the baseline, each group the materials call for, the recommendation
    std::set<std::string> groups;
    for (const variant_result& v : s.variants) groups.insert(v.spec.group);
    for (const char* g : {"baseline", "irradiance", "ao", "fresnel", "eval", "eta", "glossy"})
        EXPECT_TRUE(groups.count(g)) << g;
    EXPECT_TRUE(std::any_of(s.variants.begin(), s.variants.end(),
                            [&](const variant_result& v) { return v.spec.id == s.recommended_combination; }));
    EXPECT_EQ(s.decomposition.size(), s.materials.size());
    // each row is a chain from the variant to the reference: its steps' signed means add up to the
    // total's, and the last step is the interreflection
    for (const decomposition_row& row : s.decomposition) {
        double sum = 0;
        for (const decomposition_part& p : row.parts) sum += p.signed_mean;
        EXPECT_NEAR(sum, row.signed_total, 1e-5 + 1e-5 * std::abs(row.signed_total)) << row.material;
        ASSERT_FALSE(row.parts.empty());
        EXPECT_EQ(row.parts.back().name, "interreflection") << row.material;
    }
    EXPECT_TRUE(s.fresnel_fit.has_value());
    // the bunny and the ground are Lambertian: GTAO's cubic refitted beside the published one
    ASSERT_TRUE(s.ao_bounce_fit.has_value());
    EXPECT_LE(s.ao_bounce_fit->rms_fitted, s.ao_bounce_fit->rms_published + 1e-9);
    EXPECT_TRUE(j["scenes"][0]["fits"].contains("ao_bounce"));
    for (const json& v : j["scenes"][0]["variants"])
        for (const char* key : {"id", "label", "group", "settings", "precompute_seconds", "frame_seconds",
                                "gpu_cost", "precompute_bytes", "error", "images", "pareto"})
            EXPECT_TRUE(v.contains(key)) << key;

    // the ladder's error falls with spp: HDR-FLIP at every rung; relMSE, which one caustic firefly
    // of a rung can dominate, from the first rung to the last
    ASSERT_GE(s.convergence.size(), 3u);
    for (size_t i = 1; i < s.convergence.size(); ++i)
        EXPECT_LT(s.convergence[i].error.flip_mean, s.convergence[i - 1].error.flip_mean) << i;
    // (the raw relMSE: the corrected one subtracts the halves' difference, which one firefly in a
    // half can make larger than a rung's whole error)
    auto raw_relmse = [](const error_summary& e) { return e.relmse_corrected + e.relmse_floor; };
    EXPECT_LT(raw_relmse(s.convergence.back().error), raw_relmse(s.convergence.front().error));

    // under a budget that some variants meet and others not, the choice meets it and none cheaper does
    std::vector<double> flips;
    for (const variant_result& v : s.variants) flips.push_back(v.overall.flip_mean);
    std::sort(flips.begin(), flips.end());
    study_budget budget{budget_metric::flip, flips[flips.size() / 2]};
    recommendation advice = recommend(s.variants, s.materials, budget);
    ASSERT_TRUE(advice.overall.within_budget);
    auto chosen = std::find_if(s.variants.begin(), s.variants.end(),
                               [&](const variant_result& v) { return v.spec.id == advice.overall.variant; });
    ASSERT_NE(chosen, s.variants.end());
    EXPECT_LE(chosen->overall.flip_mean, budget.value);
    for (const variant_result& v : s.variants)
        if (v.overall.flip_mean <= budget.value) {
            EXPECT_GE(v.cost.total, chosen->cost.total) << v.spec.id;
        }
    // a budget nothing meets names the closest
    recommendation none = recommend(s.variants, s.materials, {budget_metric::flip, 0});
    EXPECT_FALSE(none.overall.within_budget);
    EXPECT_EQ(none.closest, std::optional<std::string>(std::string(
                                std::min_element(s.variants.begin(), s.variants.end(), [](auto& a, auto& b) {
                                    return a.overall.flip_mean < b.overall.flip_mean;
                                })->spec.id)));

    // a second study of the same card reuses the reference
    study_result again = run_study(o);
    EXPECT_TRUE(again.scenes[0].reference.cached);
    EXPECT_EQ(again.scenes[0].reference.half_a.data, s.reference.half_a.data);
    o.reference.fresh = true;
    EXPECT_FALSE(run_study(o).scenes[0].reference.cached);

    // a cached reference of another renderer build is not reused
    o.reference.fresh = false;
    std::string meta_path = o.reference.cache_dir + "/" + s.reference.cache_key + "/meta.json";
    json meta = json::parse(std::ifstream(meta_path));
    ASSERT_EQ(meta.value("renderer_build", ""), std::string(renderer_build_identity()));
    meta["renderer_build"] = "0123456789abcdef";
    std::ofstream(meta_path) << meta.dump();
    EXPECT_FALSE(run_study(o).scenes[0].reference.cached);
}

// Where no trick meets the budget the path tracer's own ladder answers, with its cheapest rung
// within the budget (per material from that material's error); where no rung does either, its top
// rung is named as not meeting it; a budget below the reference halves' HDR-FLIP is not judged.
TEST(study, the_path_tracer_answers_where_no_trick_meets_the_budget) {
    auto flip = [](double value) {
        error_summary e;
        e.flip_mean = value;
        return e;
    };
    std::vector<material_coverage> seen{{0, "mirror", material_type::mirror, 10},
                                        {1, "ground", material_type::lambertian, 10}};
    variant_result baseline;
    baseline.spec = {"base", "the baseline", "baseline", {}};
    baseline.frame_seconds = 0.002;
    baseline.overall = flip(0.3);
    baseline.per_material = {{"mirror", flip(0.5)}, {"ground", flip(0.04)}};
    baseline.material_cost = {{"mirror", {}}, {"ground", {}}};
    std::vector<variant_result> variants{baseline};
    std::vector<convergence_point> ladder;
    for (auto [spp, seconds, overall, mirror, ground] :
         {std::tuple{1, 0.04, 0.5, 0.6, 0.3}, std::tuple{16, 0.4, 0.1, 0.12, 0.09},
          std::tuple{64, 1.7, 0.045, 0.07, 0.03}, std::tuple{256, 6.7, 0.03, 0.04, 0.02}})
        ladder.push_back({spp, seconds, flip(overall), {{"mirror", flip(mirror)}, {"ground", flip(ground)}}});
    const study_budget budget{budget_metric::flip, 0.05};

    recommendation r = recommend(variants, seen, budget, ladder, 0.02);
    EXPECT_FALSE(r.below_noise);
    EXPECT_FALSE(r.overall.within_budget);
    ASSERT_TRUE(r.overall.path_tracer.has_value());
    EXPECT_TRUE(r.overall.path_tracer->within_budget);
    EXPECT_EQ(r.overall.path_tracer->spp, 64);
    EXPECT_DOUBLE_EQ(r.overall.path_tracer->seconds, 1.7);
    EXPECT_NE(r.overall.sentence.find("the path tracer does from 64 spp"), std::string::npos)
        << r.overall.sentence;
    // the mirror needs 256 spp; the ground is met by the trick itself
    ASSERT_TRUE(r.per_material["mirror"].path_tracer.has_value());
    EXPECT_EQ(r.per_material["mirror"].path_tracer->spp, 256);
    EXPECT_TRUE(r.per_material["ground"].within_budget);
    EXPECT_FALSE(r.per_material["ground"].path_tracer.has_value());

    // a budget no rung meets: the top rung, said not to meet it
    recommendation tight = recommend(variants, seen, {budget_metric::flip, 0.025}, ladder, 0.02);
    ASSERT_TRUE(tight.overall.path_tracer.has_value());
    EXPECT_FALSE(tight.overall.path_tracer->within_budget);
    EXPECT_EQ(tight.overall.path_tracer->spp, 256);
    EXPECT_NE(tight.overall.sentence.find("not even the path tracer at 256 spp"), std::string::npos)
        << tight.overall.sentence;

    // below the halves' own HDR-FLIP: nothing recommended, nothing said to be not needed
    recommendation noisy = recommend(variants, seen, {budget_metric::flip, 0.015}, ladder, 0.02);
    ASSERT_TRUE(noisy.below_noise.has_value());
    EXPECT_TRUE(noisy.overall.variant.empty());
    EXPECT_FALSE(noisy.overall.within_budget);
    EXPECT_FALSE(noisy.closest.has_value());
    EXPECT_TRUE(noisy.not_needed.empty());
    for (const auto& [name, m] : noisy.per_material) EXPECT_TRUE(m.variant.empty()) << name;
    // at the halves' HDR-FLIP itself it is judged
    EXPECT_FALSE(recommend(variants, seen, {budget_metric::flip, 0.02}, ladder, 0.02).below_noise);
}

// The cache key names the renderer's build: another build's reference is kept under another key.
TEST(study, the_reference_cache_key_names_the_renderer_build) {
    std::string card = std::string(IBLAB_SCENES) + "/mirror_sphere.json";
    scene s = load_scene({card, "", 16, 12});
    reference_options o;
    std::string here = reference_cache_key(card, s, o);
    EXPECT_EQ(here, reference_cache_key(card, s, o, {}, renderer_build_identity()));
    EXPECT_NE(here, reference_cache_key(card, s, o, {}, "0123456789abcdef"));
    EXPECT_EQ(renderer_build_identity().size(), 16u);
}

const decomposition_part& part_named(const decomposition_row& row, const std::string& name) {
    for (const decomposition_part& p : row.parts)
        if (p.name == name) return p;
    ADD_FAILURE() << "no part " << name << " in " << row.material;
    return row.parts.front();
}

// The study of a scene made in code (not cached), with a 1-second reference.
scene_study study_of(const scene& s) {
    bvh accel(s);
    testing::temp_dir dir;
    study_options o = small_options(dir);
    o.reference.time_budget = 1;
    return study_scene(s, accel, "made-in-code", "", o);
}

TEST(study, decomposition_is_exact_for_a_plane_under_the_open_sky) {
    // nothing to interreflect with, nothing to occlude: both parts are zero within the noise
    scene s = testing::make_scene({testing::make_quad({0, 0, 0}, {0, 1, 0}, 20, 0)},
                                  {testing::lambertian(vec3(0.5f))}, testing::linear_envmap(1, 0.5f),
                                  look_at({0, 2, 0.5f}, {0, 0, 0}, {0, 1, 0}, 40 * pi / 180), 16, 16);
    scene_study st = study_of(s);
    ASSERT_EQ(st.decomposition.size(), 1u);
    const decomposition_row& row = st.decomposition[0];
    for (const char* name : {"interreflection", "visibility separation"}) {
        const decomposition_part& p = part_named(row, name);
        EXPECT_LT(std::abs(p.value), 4 * p.standard_error + 1e-6)
            << name << " " << p.value << " +- " << p.standard_error;
        EXPECT_LT(p.standard_error, 2e-3) << name;  // and the noise is small enough to tell
    }
    // and the best approximation is exact too: 9-term SH holds a sky linear in y exactly, nothing occludes
    EXPECT_LT(std::abs(row.total), 1e-3);
}

TEST(study, decomposition_is_exact_for_a_mirror_sphere_alone) {
    // the environment at infinity is all a lone mirror sphere reflects: reflection mapping's error
    // is the bilinear lookup against the reference's nearest texel, tiny for a smooth sky
    scene s = testing::make_scene({testing::make_sphere({0, 0, 0}, 1, 64, 32, true, 0)}, {testing::mirror()},
                                  testing::linear_envmap(1, 0.5f),
                                  look_at({0, 0, 4}, {0, 0, 0}, {0, 1, 0}, 20 * pi / 180), 16, 16);
    scene_study st = study_of(s);
    ASSERT_EQ(st.decomposition.size(), 1u);
    const decomposition_part& mapping = part_named(st.decomposition[0], "reflection mapping");
    EXPECT_LT(std::abs(mapping.value), 1e-3 + 4 * mapping.standard_error) << mapping.value;
    const decomposition_part& inter = part_named(st.decomposition[0], "interreflection");
    EXPECT_LT(std::abs(inter.value), 4 * inter.standard_error + 1e-6) << inter.value;
}

TEST(study, a_budget_is_parsed_or_refused_in_one_line) {
    study_budget b = parse_budget("ssim=0.9");
    EXPECT_EQ(b.metric, budget_metric::ssim);
    EXPECT_DOUBLE_EQ(b.value, 0.9);
    EXPECT_THROW(parse_budget("psnr=30"), error);
    EXPECT_THROW(parse_budget("flip=abc"), error);
    EXPECT_THROW(parse_budget("flip"), error);
}

}  // namespace
}  // namespace iblab
