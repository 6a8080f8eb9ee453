#include "renderer/integrator.h"

#include <array>

#include "core/error.h"
#include "core/prefetch.h"
#include "renderer/sampling.h"
#include "scene/dispersion.h"

namespace iblab {

namespace {

// Light from the punctual lights and one environment sample, weighted by MIS against BSDF
// sampling (power heuristic) or, with light_sampling::env, alone; the caller multiplies by the
// path throughput.
vec3 direct_light(const render_context& ctx, light_sampling strategy, const surface& s, vec3 wo,
                  const std::optional<env_sampler::sample_result>& ls, uint32_t& rays) {
    vec3 result;
    for (const punctual_light& light : ctx.s.lights) {
        vec3 wi, intensity = light.intensity;
        float distance = INFINITY;
        if (light.type == punctual_light::kind::directional) {
            wi = -light.direction;
        } else {
            vec3 d = light.position - s.p;
            distance = length(d);
            wi = d / distance;
            intensity = intensity / (distance * distance);
        }
        vec3 f = bsdf_eval(s, wo, wi);
        if (is_black(f)) continue;
        ++rays;
        ray shadow = spawn_ray(s.p, s.ng, wi, distance);
        if (std::isfinite(distance)) shadow.tmax = length(light.position - shadow.origin);
        if (!ctx.accel.occluded(shadow)) result += f * intensity;
    }
    if (ls) {
        vec3 f = bsdf_eval(s, wo, ls->wi);
        if (!is_black(f)) {
            ++rays;
            float weight =
                strategy == light_sampling::mis ? power_heuristic(ls->pdf, bsdf_pdf(s, wo, ls->wi)) : 1;
            if (!ctx.accel.occluded(spawn_ray(s.p, s.ng, ls->wi)))
                result += f * ls->radiance * (weight / ls->pdf);
        }
    }
    return result;
}

// Environment light arriving along a BSDF-sampled direction, MIS-weighted against light
// sampling; whole with light_sampling::bsdf, none with env (the light sample counts it).
vec3 env_hit(const render_context& ctx, light_sampling strategy, const env_sampler::located& dir,
             bool after_delta, float bsdf_pdf_value) {
    auto [radiance, light_pdf] = ctx.env.lookup(dir);
    if (after_delta) return radiance;
    switch (strategy) {
        case light_sampling::mis: return radiance * power_heuristic(bsdf_pdf_value, light_pdf);
        case light_sampling::bsdf: return radiance;
        case light_sampling::env: return vec3(0);
    }
    return vec3(0);
}

// First-hit layers: AO, E(n) and the integral of V L cos, each from one cosine-weighted and
// (for the irradiances) one environment sample, combined by MIS.
void first_hit_estimates(const render_context& ctx, const trace_options& options, const surface& s, vec3 wo,
                         sampler& aov, first_hit& out, uint32_t& rays) {
    // the shading normal on wo's side of the surface, as the Lambertian lobe uses it
    vec3 ng = dot(wo, s.ng) >= 0 ? s.ng : -s.ng;
    vec3 n = dot(wo, s.ng) >= 0 ? s.ns : -s.ns;
    vec3 wc =
        frame::from_normal(n).to_world(sample_cosine_hemisphere(aov.draw2d(sample_dimension::aov_cosine)));
    float cos_c = dot(wc, n);
    bool wc_above = dot(wc, ng) > 0 && cos_c > 0;  // below the geometric surface: occluded by it
    bool ao_visible = false;
    if (options.ao && wc_above) {
        ++rays;
        ao_visible = !ctx.accel.occluded(spawn_ray(s.p, ng, wc, options.ao_distance));
        out.ao = ao_visible ? 1.0f : 0.0f;
    }
    if (!options.irradiance && !options.visible_irradiance) return;
    auto ls = ctx.env.sample(aov.draw2d(sample_dimension::aov_light));
    if (cos_c > 0) {
        auto [radiance, light_pdf] = ctx.env.lookup(wc);
        vec3 e = radiance * (pi * power_heuristic(cosine_hemisphere_pdf(cos_c), light_pdf));
        out.irradiance += e;
        if (options.visible_irradiance && wc_above) {
            bool reuse_ao_ray = options.ao && std::isinf(options.ao_distance);
            if (!reuse_ao_ray) ++rays;
            bool visible = reuse_ao_ray ? ao_visible : !ctx.accel.occluded(spawn_ray(s.p, ng, wc));
            if (visible) out.visible_irradiance += e;
        }
    }
    if (ls) {
        float cos_l = dot(ls->wi, n);
        if (cos_l > 0) {
            vec3 e =
                ls->radiance * (cos_l * power_heuristic(ls->pdf, cosine_hemisphere_pdf(cos_l)) / ls->pdf);
            out.irradiance += e;
            if (options.visible_irradiance && dot(ls->wi, ng) > 0) {
                ++rays;
                if (!ctx.accel.occluded(spawn_ray(s.p, ng, ls->wi))) out.visible_irradiance += e;
            }
        }
    }
    if (!options.irradiance) out.irradiance = vec3(0);
}

}  // namespace

float roulette_survival(vec3 throughput, float compression) {
    return std::min(std::sqrt(max_component(throughput) / compression), 1.0f);
}

ray spawn_ray(vec3 p, vec3 ng, vec3 dir, float tmax) {
    float offset = 1e-5f * (1 + max_abs_component(p));
    return {p + ng * (dot(dir, ng) > 0 ? offset : -offset), dir, tmax};
}

surface make_surface(const scene& sc, const hit& h, vec3 wo) {
    const mesh& m = sc.meshes[size_t(h.mesh)];
    const auto& tri = m.triangles[size_t(h.triangle)];
    float b0 = 1 - h.u - h.v;
    vec3 p0 = m.positions[tri[0]], p1 = m.positions[tri[1]], p2 = m.positions[tri[2]];
    surface s;
    s.p = p0 * b0 + p1 * h.u + p2 * h.v;
    s.ng = normalize(cross(p1 - p0, p2 - p0));
    s.ns = s.ng;
    if (!m.normals.empty()) {
        vec3 n = m.normals[tri[0]] * b0 + m.normals[tri[1]] * h.u + m.normals[tri[2]] * h.v;
        float len = length(n);
        if (len > 0) s.ns = n / len;
        if (dot(s.ns, s.ng) < 0) s.ng = -s.ng;  // the winding disagrees with the normals
    }
    const material& mat = sc.materials[size_t(m.material)];
    s.type = mat.type;
    s.base_color = mat.base_color;
    if (mat.base_color_texture >= 0 && !m.uvs.empty()) {
        vec2 uv0 = m.uvs[tri[0]], uv1 = m.uvs[tri[1]], uv2 = m.uvs[tri[2]];
        vec2 uv{uv0.x * b0 + uv1.x * h.u + uv2.x * h.v, uv0.y * b0 + uv1.y * h.u + uv2.y * h.v};
        s.base_color *= sample_texture(sc.textures[size_t(mat.base_color_texture)], uv);
    }
    s.ior = mat.ior;
    s.alpha = mat.alpha;
    if (mat.type != material_type::dielectric && dot(wo, s.ng) < 0) {  // two-sided
        s.ng = -s.ng;
        s.ns = -s.ns;
    }
    return s;
}

namespace {

// One path between bounces: what the loop of trace_sample carries from one ray to the next.
struct path {
    sample_result result;
    vec3 throughput{1};
    ray r;
    bool after_delta = true;  // the camera counts as a delta vertex
    // Every vertex so far delta: the camera sees the next hit, directly or in mirrors and glass.
    bool seen_from_camera = true;
    float last_pdf = 0;
    int channel = -1;  // the channel it carries, once split at a dispersive surface
    int bounce = 0;
    float compression = 1;  // of the throughput: radiance's across the refractions so far
    bool gathers = false;   // this bounce's ray hit a surface that takes an environment sample
    env_sampler::begun_sample light_begun;            // its first step
    env_sampler::located beyond;                      // where the ray ends if it escapes
    std::optional<env_sampler::sample_result> light;  // the environment sample, at a non-delta hit
};

// The bounce's environment light sample. A surface seen in mirrors or glass: stratified with the
// film point (rng.h says why and where else).
vec2 light_draw(const path& p, const sampler& beauty) {
    int draw = sample_dimension::light(p.bounce);
    return p.bounce > 0 && p.seen_from_camera && draw < sampler::stratified_draws
               ? beauty.film_joint_draw2d(draw)
               : beauty.draw2d(draw);
}

// Between traversal and shading: starts loading what the shading of the bounce reads, and
// says whether the hit gathers light, whose environment sample the caller begins
// (light_draw). The draws of a bounce are made only where they are used, there and in
// scatter: each is a function of its dimension alone, so that one left out shifts nothing
// (most rays end in the environment or on mirrors and glass).
void after_traversal(const render_context& ctx, const trace_options& options, path& p,
                     const std::optional<hit>& h) {
    if (!h) {
        p.gathers = false;
        p.beyond = ctx.env.locate(p.r.direction);
        return;
    }
    const material& mat = ctx.s.materials[size_t(ctx.s.meshes[size_t(h->mesh)].material)];
    p.gathers = !is_delta(mat) && p.bounce < options.max_depth && options.light != light_sampling::bsdf;
    prefetch(&ctx.s.meshes[size_t(h->mesh)].triangles[size_t(h->triangle)]);
}

// Then the environment sample, finished ahead of the rest of the hit's shading.
void sample_env_light(const render_context& ctx, path& p) {
    p.light = p.gathers ? ctx.env.finish_sample(p.light_begun) : std::nullopt;
}

bool scatter(const render_context& ctx, const trace_options& options, path& p, surface s, const material& mat,
             sampler& beauty, sampler& aov);

// The rest of the bounce, from its hit (or miss): light gathered at the hit and the next ray.
// False when the path ends.
bool after_trace(const render_context& ctx, const trace_options& options, path& p,
                 const std::optional<hit>& h, sampler& beauty, sampler& aov) {
    sample_result& result = p.result;
    if (!h) {
        result.radiance += p.throughput * env_hit(ctx, options.light, p.beyond, p.after_delta, p.last_pdf);
        return false;
    }
    vec3 wo = -p.r.direction;
    surface s = make_surface(ctx.s, *h, wo);
    const material& mat = ctx.s.materials[size_t(ctx.s.meshes[size_t(h->mesh)].material)];
    if (p.bounce == 0) {
        result.first.hit = true;
        result.first.albedo = s.base_color;
        result.first.normal = s.ns;
        result.first.depth = h->t;
        result.first.gltf_mesh = ctx.s.meshes[size_t(h->mesh)].gltf_mesh;
        result.first.material = ctx.s.meshes[size_t(h->mesh)].material;
        if (options.ao || options.irradiance || options.visible_irradiance)
            first_hit_estimates(ctx, options, s, wo, aov, result.first, result.rays);
    }
    if (p.bounce >= options.max_depth) return false;
    return scatter(ctx, options, p, s, mat, beauty, aov);
}

// The path's bounces from its current ray to its end, one ray at a time.
void trace_to_end(const render_context& ctx, const trace_options& options, path& p, sampler& beauty,
                  sampler& aov) {
    for (;;) {
        ++p.result.rays;
        std::optional<hit> h = ctx.accel.intersect(p.r);
        after_traversal(ctx, options, p, h);
        if (p.gathers) p.light_begun = ctx.env.begin_sample(light_draw(p, beauty));
        sample_env_light(ctx, p);
        if (!after_trace(ctx, options, p, h, beauty, aov)) break;
    }
}

// A way the path splits into, to be traced to its end on its own: the path's state with none of
// its results, which add_branch adds to the path's once the branch is done.
path branch_of(const path& p) {
    path branch = p;
    branch.result = sample_result{};
    return branch;
}
void add_branch(path& p, const path& branch) {
    p.result.radiance += branch.result.radiance;
    p.result.rays += branch.result.rays;
}

// The next ray of the path, along the direction its BSDF sampled at s.
void follow(path& p, const surface& s, const bsdf_sample& bs) {
    p.compression *= bs.compression;
    p.after_delta = bs.delta;
    p.seen_from_camera = p.seen_from_camera && bs.delta;
    p.last_pdf = bs.pdf;
    p.r = spawn_ray(s.p, s.ng, bs.wi);
}

vec3 channel_mask(int channel) {
    vec3 mask;
    mask[channel] = 1;
    return mask;
}

// Where a camera ray meets a smooth dielectric the path splits in two: its reflection, weighted
// by the reflectance F, is traced here to its end, and the path goes on as the refraction; the
// return is the refraction's weight, 1 - F (1 where either way has all of the light, F = 0 or 1).
// Choosing one way with probability F left a glass ball's pixels as noisy as their rarer
// way's own light, sampled by the few samples that took it: in glass_sphere (direct), the ball's
// reflection of the shadowed floor. Splitting there cut the ball's variance per sample 4x for
// 13% more rays; at the later bounces too, it cost 30% more rays for no gain in efficiency.
float split_off_reflection(const render_context& ctx, const trace_options& options, path& p, const surface& s,
                           vec3 wo, sampler& beauty, sampler& aov) {
    float reflectance = dielectric_reflectance(s, wo);
    if (!(reflectance > 0 && reflectance < 1)) return 1;
    std::optional<bsdf_sample> reflected = bsdf_sample_direction(s, wo, {0, 0}, 0);
    if (reflected) {
        path q = branch_of(p);
        q.throughput *= reflected->weight * reflectance;
        follow(q, s, *reflected);
        ++q.bounce;
        trace_to_end(ctx, options, q, beauty, aov);
        add_branch(p, q);
    }
    return 1 - reflectance;
}

// Light gathered at the surface s of the path's hit, and the path's next ray; false when the
// path ends.
bool scatter(const render_context& ctx, const trace_options& options, path& p, surface s, const material& mat,
             sampler& beauty, sampler& aov) {
    sample_result& result = p.result;
    vec3 wo = -p.r.direction;
    if (mat.type == material_type::dielectric && mat.abbe > 0) {
        if (p.channel < 0) {
            // At its first dispersive surface the path splits into the three channel wavelengths,
            // which go on with the same draws: channels 1 and 2 here, to their ends, and channel
            // 0 as p. Picking one channel, weighted by 3, left the dispersive glass of the default
            // scene 5.4x noisier per sample than the same glass without dispersion.
            for (int channel : {1, 2}) {
                path q = branch_of(p);
                q.channel = channel;
                q.throughput *= channel_mask(channel);
                if (scatter(ctx, options, q, s, mat, beauty, aov)) trace_to_end(ctx, options, q, beauty, aov);
                add_branch(p, q);
            }
            p.channel = 0;
            p.throughput *= channel_mask(0);
        }
        s.ior = ior_at_wavelength(mat.ior, mat.abbe, channel_wavelengths_nm[size_t(p.channel)]);
    }

    bool delta = is_delta(mat);
    if (!delta)
        result.radiance += p.throughput * direct_light(ctx, options.light, s, wo, p.light, result.rays);
    // The direction's draw, for the surfaces that sample a lobe (a glossy one seen from the camera
    // turns with the film point: its draw is stratified with it, rng.h); the lobe's, for glass,
    // and the roulette's.
    vec2 u_bsdf = delta ? vec2{}
                  : mat.type == material_type::glossy && p.bounce == 0
                      ? beauty.film_joint_draw2d(sample_dimension::bsdf(0))
                      : beauty.draw2d(sample_dimension::bsdf(p.bounce));
    bool roulette = options.integrator == integrator_type::path && p.bounce >= 3;
    vec2 u_lobe_roulette = mat.type == material_type::dielectric || roulette
                               ? beauty.draw2d(sample_dimension::lobe_and_roulette(p.bounce))
                               : vec2{};
    float branch_weight = 1;
    if (mat.type == material_type::dielectric && p.bounce == 0) {
        branch_weight = split_off_reflection(ctx, options, p, s, wo, beauty, aov);
        if (branch_weight < 1) u_lobe_roulette.x = 1;  // p goes on as the refraction
    }
    std::optional<bsdf_sample> bs = bsdf_sample_direction(s, wo, u_bsdf, u_lobe_roulette.x);
    if (!bs) return false;
    p.throughput *= bs->weight * branch_weight;
    if (is_black(p.throughput)) return false;

    if (!delta && options.integrator == integrator_type::direct) {
        // The last segment: light straight from the environment, or nothing.
        if (options.light == light_sampling::env) return false;  // the light sample has counted it
        ++result.rays;
        if (!ctx.accel.occluded(spawn_ray(s.p, s.ng, bs->wi)))
            result.radiance +=
                p.throughput * env_hit(ctx, options.light, ctx.env.locate(bs->wi), false, bs->pdf);
        return false;
    }
    follow(p, s, *bs);

    if (roulette) {
        // Russian roulette, weighted by the survival probability (roulette_survival). The former
        // min(throughput, 0.95) cost 3.5-12% more variance per sample for 0.3-1.8% fewer rays
        // (glass_sphere, default, diffuse_sunlit, mirror_suzanne; 160x120 at 64 and 256 spp).
        float survive = roulette_survival(p.throughput, p.compression);
        if (u_lobe_roulette.y >= survive) return false;
        p.throughput = p.throughput / survive;
    }
    ++p.bounce;
    return true;
}

}  // namespace

sample_result trace_sample(const render_context& ctx, const trace_options& options, const ray& camera_ray,
                           sampler& beauty, sampler& aov) {
    path p;
    p.r = camera_ray;
    trace_to_end(ctx, options, p, beauty, aov);
    return p.result;
}

void trace_samples(const render_context& ctx, const trace_options& options,
                   std::span<const camera_sample> samples, std::span<sample_result> results) {
    constexpr size_t n_max = bvh::packet_size;
    const size_t n = samples.size();
    IBLAB_CHECK(n <= n_max && results.size() >= n);
    std::array<path, n_max> paths;
    std::array<ray, n_max> rays;
    std::array<bool, n_max> active{};
    std::array<std::optional<hit>, n_max> hits;
    for (size_t i = 0; i < n; ++i) {
        paths[i].r = samples[i].r;
        active[i] = true;
    }
    // Every live path advances one bounce at a time; their rays are traced as one packet, the
    // camera rays as a coherent one.
    for (bool coherent = true;; coherent = false) {
        size_t live = 0;
        for (size_t i = 0; i < n; ++i)
            if (active[i]) {
                ++paths[i].result.rays;
                rays[i] = paths[i].r;
                ++live;
            }
        if (live == 0) break;
        ctx.accel.intersect(std::span(rays).first(n), std::span(active).first(n), hits, coherent);
        // the environment samples of the hits that gather light, begun together so that their
        // walks down the sampling table load their lines at once
        std::array<size_t, n_max> gathering;
        std::array<vec2, n_max> light_u;
        size_t gathers = 0;
        for (size_t i = 0; i < n; ++i)
            if (active[i]) {
                after_traversal(ctx, options, paths[i], hits[i]);
                if (paths[i].gathers) {
                    gathering[gathers] = i;
                    light_u[gathers++] = light_draw(paths[i], *samples[i].beauty);
                }
            }
        std::array<env_sampler::begun_sample, n_max> begun;
        ctx.env.begin_samples(std::span(light_u).first(gathers), std::span(begun).first(gathers));
        for (size_t j = 0; j < gathers; ++j) paths[gathering[j]].light_begun = begun[j];
        for (size_t i = 0; i < n; ++i)
            if (active[i]) sample_env_light(ctx, paths[i]);
        for (size_t i = 0; i < n; ++i)
            if (active[i])
                active[i] = after_trace(ctx, options, paths[i], hits[i], *samples[i].beauty, *samples[i].aov);
    }
    for (size_t i = 0; i < n; ++i) results[i] = paths[i].result;
}

}  // namespace iblab
