// run_study: for each scene the reference, the variants, the recommended combination, the
// decomposition and the recommendation.
#include "study/study.h"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <thread>

#include "core/cpu_model.h"
#include "core/error.h"

namespace iblab {

namespace {

// The CPU and the threads used.
std::string cpu_name() {
    return fmt::format("{}, {} threads", cpu_model(), std::thread::hardware_concurrency());
}

}  // namespace

scene_study study_scene(const scene& s, const bvh& accel, const std::string& name, const std::string& card,
                        const study_options& o) {
    auto say = [&](const std::string& line) {
        if (o.progress) o.progress(line);
    };
    scene_study out;
    out.card = card;
    out.name = name;
    out.width = s.film.width;
    out.height = s.film.height;
    say(fmt::format("{}: {}x{}", out.name, out.width, out.height));
    out.reference = make_reference(s, accel, card, o.reference, o.progress);
    const study_reference& ref = out.reference;
    pixel_mask objects = object_mask(ref.material_id);
    if (std::count(objects.begin(), objects.end(), uint8_t(1)) == 0)
        throw error(card, "the camera sees no object: there is nothing to study");
    out.flip_between_halves = mean_over(hdr_flip(ref.half_a, ref.half_b).error, objects);
    out.materials = material_coverages(s, ref.material_id);
    for (const ladder_step& step : ref.ladder) {
        metric_maps maps = compute_metric_maps(step.beauty, ref.average);
        convergence_point c{step.spp,
                            step.seconds,
                            measure_errors(step.beauty, ref.half_a, ref.half_b, ref.average, maps, objects),
                            {}};
        for (const material_coverage& m : out.materials)
            c.per_material[m.name] = measure_errors(step.beauty, ref.half_a, ref.half_b, ref.average, maps,
                                                    material_mask(ref.material_id, m.index));
        out.convergence.push_back(std::move(c));
    }
    bool glass = std::any_of(out.materials.begin(), out.materials.end(),
                             [](const material_coverage& m) { return m.type == material_type::dielectric; });
    if (glass) out.fresnel_fit = fit_scene_fresnel(s, accel);
    std::vector<ao_bounce_sample> bounce =
        ao_bounce_samples(ref.average, ref.direct.ao, ref.direct.irradiance, ref.direct.albedo,
                          lambertian_pixels(s, ref.material_id));
    if (bounce.size() >= 6) out.ao_bounce_fit = fit_ao_bounce(bounce);

    std::vector<variant_spec> specs = study_variants(s, out.materials, out.fresnel_fit, out.skipped);
    precompute_store store;
    auto run = [&](const variant_spec& spec) {
        out.variants.push_back(
            run_variant(s, accel, spec, ref, out.materials, out.fresnel_fit, store, o.frame_repeats));
        const variant_result& v = out.variants.back();
        say(fmt::format("variant {}: {:.2f} ms per frame, HDR-FLIP {:.4f}", v.spec.id, 1000 * v.frame_seconds,
                        v.overall.flip_mean));
    };
    for (const variant_spec& spec : specs) run(spec);
    variant_spec combined =
        describe_variant(s, out.materials, recommended_combination(out.variants, o.budget), "recommended");
    out.recommended_combination = combined.id;
    if (std::none_of(out.variants.begin(), out.variants.end(),
                     [&](const variant_result& v) { return v.spec.id == combined.id; }))
        run(combined);
    mark_pareto_front(out.variants, o.budget);
    out.advice = recommend(out.variants, out.materials, o.budget, out.convergence, out.flip_between_halves);
    say("decomposition");
    out.decomposition = decompose(s, accel, ref, out.materials, out.variants, out.fresnel_fit, store);
    return out;
}

study_budget parse_budget(const std::string& text) {
    size_t eq = text.find('=');
    if (eq == std::string::npos)
        throw error("--budget", "expected flip=X, relmse=X or ssim=X, not '" + text + "'");
    study_budget b;
    b.metric = parse_enum<budget_metric>(text.substr(0, eq), "--budget");
    size_t used = 0;
    try {
        b.value = std::stod(text.substr(eq + 1), &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used == 0 || used != text.size() - eq - 1 || !std::isfinite(b.value))
        throw error("--budget", "expected a number after '=', not '" + text.substr(eq + 1) + "'");
    const metric_range& range = budget_metric_ranges[size_t(b.metric)];
    bool above_low = b.value > range.low || (range.low_included && b.value == range.low);
    bool below_high = b.value < range.high || (range.high_included && b.value == range.high);
    if (!above_low || !below_high)
        throw error("--budget", fmt::format("{} is outside what {} can take ({})", text, to_string(b.metric),
                                            range.text));
    return b;
}

study_result run_study(const study_options& o) {
    if (o.cards.empty()) throw error("study", "no scene card given");
    study_result r;
    r.cpu = cpu_name();
    r.budget = o.budget;
    std::vector<std::string> names;
    for (const std::string& card : o.cards) {
        std::string name = std::filesystem::path(card).stem().string();
        if (std::find(names.begin(), names.end(), name) != names.end())
            throw error(card, "another card of the study has the same name '" + name + "' (images/<name>/)");
        names.push_back(name);
    }
    std::vector<sweep_scene> sweep_scenes;
    for (const std::string& card : o.cards) {
        scene_request request;
        request.path = card;
        request.width = o.width;
        request.height = o.height;
        scene s = load_scene(request);
        bvh accel(s);
        r.scenes.push_back(study_scene(s, accel, std::filesystem::path(card).stem().string(), card, o));
        sweep_scenes.push_back({r.scenes.back().name, s.env.file, r.scenes.back().materials});
    }
    r.sweeps = run_study_sweeps(sweep_scenes, o.sweeps, o.progress);
    return r;
}

}  // namespace iblab
