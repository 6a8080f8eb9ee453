#include "study/study_reference.h"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "compare/noise_floor.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "farm/references.h"
#include "renderer/render.h"
#include "renderer/render_command.h"
#include "renderer/rng.h"
#include "study/study_cache.h"

namespace iblab {

namespace {

// The seeds of the independent renders: the halves' chunks, the direct halves, the ladder.
constexpr uint64_t seed_half_a = 1, seed_half_b = 2, seed_direct = 3, seed_ladder = 4;

float luminance(const image& img, size_t p) {
    return 0.2126f * img.data[p * 3] + 0.7152f * img.data[p * 3 + 1] + 0.0722f * img.data[p * 3 + 2];
}

image layer(const render_result& r, aov_kind kind) {
    for (const auto& [k, img] : r.layers)
        if (k == kind) return img;
    return {};
}

render_options options_for(const reference_options& o, integrator_type integrator, int spp, uint64_t seed) {
    render_options r;
    r.integrator = integrator;
    r.spp = spp;
    r.seed = seed;
    r.max_depth = o.max_depth;
    r.threads = o.threads;
    r.quiet = true;
    return r;
}

// The spp-weighted mean of two independent estimates of the same pixels.
void merge_into(image& total, int total_spp, const image& chunk, int chunk_spp) {
    if (total_spp == 0) {
        total = chunk;
        return;
    }
    const double w = double(chunk_spp) / double(total_spp + chunk_spp);
    for (size_t i = 0; i < total.data.size(); ++i)
        total.data[i] = float(double(total.data[i]) * (1 - w) + double(chunk.data[i]) * w);
}

direct_half render_direct(const scene& s, const bvh& accel, const reference_options& o, uint64_t seed,
                          study_reference* ids) {
    render_options r = options_for(o, integrator_type::direct, o.direct_spp, seed);
    r.aovs = {aov_kind::ao, aov_kind::irradiance, aov_kind::visible_irradiance, aov_kind::albedo};
    if (ids) r.aovs.insert(r.aovs.end(), {aov_kind::material_id, aov_kind::mesh_id});
    render_result out = render(s, accel, r);
    if (ids) {
        ids->material_id = layer(out, aov_kind::material_id);
        ids->mesh_id = layer(out, aov_kind::mesh_id);
        ids->direct_seconds += out.seconds;
    }
    return {out.beauty, layer(out, aov_kind::ao), layer(out, aov_kind::irradiance),
            layer(out, aov_kind::visible_irradiance), layer(out, aov_kind::albedo)};
}

direct_half average_of(const direct_half& a, const direct_half& b) {
    return {iblab::average_of(a.beauty, b.beauty), iblab::average_of(a.ao, b.ao),
            iblab::average_of(a.irradiance, b.irradiance),
            iblab::average_of(a.visible_irradiance, b.visible_irradiance),
            iblab::average_of(a.albedo, b.albedo)};
}

// The halves, in chunks of fresh seeds until the noise target (or the time) is reached: the
// noise falls as 1 / sqrt(spp), so each chunk aims at the spp the last measurement predicts.
void render_halves(const scene& s, const bvh& accel, const reference_options& o, const pixel_mask& objects,
                   study_reference& r, const std::function<void(const std::string&)>& progress) {
    auto start = stopwatch_clock::now();
    if (o.time_budget > 0) {
        render_options a = options_for(o, integrator_type::path, o.max_spp_per_half, seed_half_a);
        a.time_budget = o.time_budget / 2;
        render_result ra = render(s, accel, a);
        render_result rb = render(s, accel, options_for(o, integrator_type::path, ra.spp, seed_half_b));
        r.half_a = ra.beauty;
        r.half_b = rb.beauty;
        r.spp_per_half = ra.spp;
    } else {
        int chunk = 4;
        for (uint64_t round = 0;; ++round) {
            render_result ra =
                render(s, accel, options_for(o, integrator_type::path, chunk, hash(seed_half_a, round)));
            render_result rb =
                render(s, accel, options_for(o, integrator_type::path, chunk, hash(seed_half_b, round)));
            merge_into(r.half_a, r.spp_per_half, ra.beauty, chunk);
            merge_into(r.half_b, r.spp_per_half, rb.beauty, chunk);
            r.spp_per_half += chunk;
            r.noise = reference_noise(r.half_a, r.half_b, objects);
            double elapsed = seconds_since(start), per_spp = elapsed / r.spp_per_half;
            if (progress)
                progress(fmt::format("reference: {} spp per half, noise {:.4f} (target {}), {:.1f} s",
                                     r.spp_per_half, r.noise, o.noise_target, elapsed));
            if (r.noise <= o.noise_target || r.spp_per_half >= o.max_spp_per_half) break;
            double wanted = double(r.spp_per_half) * (r.noise / o.noise_target) * (r.noise / o.noise_target);
            double affordable = (o.max_seconds - elapsed) / per_spp;
            // at least a quarter more (the estimate is noisy), at most 4x at once, within the time
            double next =
                std::clamp(wanted * 1.05 - r.spp_per_half, 0.25 * r.spp_per_half, 3.0 * r.spp_per_half);
            next = std::min({next, affordable, double(o.max_spp_per_half - r.spp_per_half)});
            if (next < 1) break;
            chunk = int(next);
        }
    }
    r.seconds = seconds_since(start);
    r.noise = reference_noise(r.half_a, r.half_b, objects);
    if (progress)
        progress(fmt::format("reference: 2 x {} spp in {:.1f} s, noise {:.4f}", r.spp_per_half, r.seconds,
                             r.noise));
}

// The farm's two halves of `card`, each checked to be a path render of this very scene (its
// content's fingerprint, the film, the integrator and the depth the study asks for).
struct farm_images {
    image a, b;
    int spp_per_half = 0;
    double seconds = 0;  // the merged renders' own rendering time, both halves
    std::vector<std::string> files;
};

farm_images read_farm_images(const scene& s, const std::string& card, const reference_options& o) {
    const farm_reference found = require_farm_reference(o.farm_plan, card);
    render_command_options wanted_render;
    wanted_render.scene.path = card;
    wanted_render.render = options_for(o, integrator_type::path, found.spp_per_half, 0);
    const nlohmann::json wanted = render_identity(s, wanted_render);
    farm_images out;
    out.spp_per_half = found.spp_per_half;
    out.files = {found.half_a, found.half_b};
    for (const std::string& file : out.files) {
        std::ifstream in(file + ".json");
        const nlohmann::json info = nlohmann::json::parse(in, nullptr, false);
        const nlohmann::json identity = info.is_object() ? info.value("identity", nlohmann::json()) : nullptr;
        if (!identity.is_object()) throw error(file + ".json", "no identity of what was rendered");
        for (const char* key : {"fingerprint", "film", "integrator", "max_depth"})
            if (identity.value(key, nlohmann::json()) != wanted[key])
                throw error(
                    file, fmt::format("the farm rendered it with {} {}, this study needs {} (a scene "
                                      "changed since, or other options: plan it again)",
                                      key, identity.value(key, nlohmann::json()).dump(), wanted[key].dump()));
        out.seconds += info.value("seconds", 0.0);
    }
    out.a = read_image(found.half_a);
    out.b = read_image(found.half_b);
    return out;
}

// The path tracer's convergence: 1, 4, 16 ... spp up to `last`, each an independent render.
void render_ladder(const scene& s, const bvh& accel, const reference_options& o, int last, study_reference& r,
                   const std::function<void(const std::string&)>& progress) {
    for (int spp = 1; spp <= last; spp *= 4) {
        render_result step =
            render(s, accel, options_for(o, integrator_type::path, spp, hash(seed_ladder, uint64_t(spp))));
        r.ladder.push_back({spp, step.seconds, step.beauty});
        if (progress) progress(fmt::format("convergence ladder: {} spp in {:.2f} s", spp, step.seconds));
    }
}

}  // namespace

pixel_mask object_mask(const image& material_id) {
    pixel_mask mask(material_id.data.size());
    for (size_t p = 0; p < mask.size(); ++p) mask[p] = material_id.data[p] != id_background;
    return mask;
}

pixel_mask material_mask(const image& material_id, int index) {
    pixel_mask mask(material_id.data.size());
    for (size_t p = 0; p < mask.size(); ++p) mask[p] = material_id.data[p] == float(index);
    return mask;
}

double reference_noise(const image& a, const image& b, const pixel_mask& objects) {
    std::vector<double> relative;
    for (size_t p = 0; p < objects.size(); ++p) {
        if (!objects[p]) continue;
        double ya = luminance(a, p), yb = luminance(b, p);
        relative.push_back(ya + yb > 0 ? std::abs(ya - yb) / (ya + yb) : 0);
    }
    if (relative.empty()) return 0;
    auto middle = relative.begin() + long(relative.size() / 2);
    std::nth_element(relative.begin(), middle, relative.end());
    return *middle / 0.6745;
}

study_reference make_reference(const scene& s, const bvh& accel, const std::string& card,
                               const reference_options& o,
                               const std::function<void(const std::string&)>& progress) {
    namespace fs = std::filesystem;
    const bool cache = !card.empty();  // a scene made in code has no files to key it by
    std::optional<farm_images> farm;
    if (!o.farm_plan.empty()) {
        if (card.empty()) throw error("", "a farm's reference needs the scene's card");
        farm = read_farm_images(s, card, o);
    }
    const std::string key =
        cache ? reference_cache_key(card, s, o, farm ? farm->files : std::vector<std::string>{}) : "";
    const std::string folder =
        (fs::path(o.cache_dir.empty() ? default_cache_dir() : o.cache_dir) / key).string();
    study_reference r;
    if (cache && !o.fresh)
        if (std::optional<study_reference> cached = read_cached_reference(folder)) {
            r = std::move(*cached);
            r.cached = true;
        }
    if (r.cached) {
        if (progress) progress(fmt::format("reference: reusing the cached one in {}", folder));
    } else {
        if (progress) progress(fmt::format("reference: direct integrator, 2 x {} spp", o.direct_spp));
        r.direct_a = render_direct(s, accel, o, hash(seed_direct, 0), &r);
        r.direct_b = render_direct(s, accel, o, hash(seed_direct, 1), nullptr);
        r.direct_seconds *= 2;  // the second half takes as long as the first
        r.direct_spp = o.direct_spp;
        pixel_mask objects = object_mask(r.material_id);
        if (farm) {
            r.half_a = std::move(farm->a);
            r.half_b = std::move(farm->b);
            r.spp_per_half = farm->spp_per_half;
            r.seconds = farm->seconds;
            r.noise = reference_noise(r.half_a, r.half_b, objects);
            r.farm_plan = std::filesystem::absolute(o.farm_plan).string();
            r.farm_halves = farm->files;
            if (progress)
                progress(fmt::format("reference: the farm's 2 x {} spp ({}), noise {:.4f}", r.spp_per_half,
                                     r.farm_plan, r.noise));
            render_ladder(s, accel, o, std::max(1, r.spp_per_half / farm_ladder_divisor), r, progress);
        } else {
            render_halves(s, accel, o, objects, r, progress);
            render_ladder(s, accel, o, r.spp_per_half, r, progress);
        }
    }
    r.cache_key = key;
    r.noise_target = farm || o.time_budget > 0 ? 0 : o.noise_target;
    r.time_budget = farm ? 0 : o.time_budget;
    r.average = iblab::average_of(r.half_a, r.half_b);
    r.direct = average_of(r.direct_a, r.direct_b);
    if (cache && !r.cached) write_cached_reference(folder, r);
    return r;
}

}  // namespace iblab
