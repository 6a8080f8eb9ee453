#include "approx/approx_render.h"

#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>

#include "approx/ao_bake.h"
#include "approx/ao_multibounce.h"
#include "approx/env_filter.h"
#include "approx/fresnel_schlick.h"
#include "approx/glossy_prefilter.h"
#include "approx/irradiance_convolve.h"
#include "approx/ray_differentials.h"
#include "approx/sh9.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "renderer/integrator.h"
#include "renderer/render.h"
#include "scene/dispersion.h"

namespace iblab {

namespace {

float ambient_occlusion(const scene& s, const bvh& accel, const approx_options& o,
                        const approx_precomputation& pre, const hit& h, const surface& sf, sampler& rng) {
    switch (o.ao) {
        case ao_source::none: return 1;
        case ao_source::vertex: {
            const auto& ao = pre.vertex_ao[size_t(h.mesh)];
            const auto& tri = s.meshes[size_t(h.mesh)].triangles[size_t(h.triangle)];
            return ao[tri[0]] * (1 - h.u - h.v) + ao[tri[1]] * h.u + ao[tri[2]] * h.v;
        }
        case ao_source::pixel: {
            // the same estimator as the bake, at the hit point
            frame f = frame::from_normal(sf.ns);
            int open = 0;
            for (int i = 0; i < o.ao_rays; ++i) {
                vec3 d = f.to_world(sample_cosine_hemisphere(rng.next2d()));
                open += dot(d, sf.ng) > 0 && !accel.occluded(spawn_ray(sf.p, sf.ng, d));
            }
            return float(open) / float(o.ao_rays);
        }
    }
    return 1;
}

// One map and the filter its lookups take; `counts`, where given, tallies them.
// A local probe's map is looked up towards where the ray from `origin` meets its proxy.
struct env_lookup {
    const envmap& map;
    const std::vector<envmap>& coarser;
    const lookup_settings& settings;
    lookup_counts* counts = nullptr;
    const probe_geometry* probe = nullptr;
    vec3 origin{};
    vec3 operator()(vec3 dir, const direction_differential& d) const {
        if (probe) dir = probe_direction(*probe, origin, dir);
        if (!counts) return sample_filtered(map, coarser, dir, d, settings);
        int probes = 0;
        vec3 c = sample_filtered(map, coarser, dir, d, settings, &probes);
        counts->lookups += 1;
        counts->probes += uint64_t(probes);
        return c;
    }
};

// `light` and `window`: the map's SH and its window, or a local probe's.
vec3 irradiance(const scene& s, const approx_options& o, const approx_precomputation& pre, const sh9& light,
                const std::array<float, 3>& window, const env_lookup& irradiance_map, vec3 n,
                const direction_differential& dn) {
    switch (o.irradiance) {
        case irradiance_source::sh9: return sh9_irradiance(light, n, window);
        case irradiance_source::map: return irradiance_map(n, dn);
        case irradiance_source::exact: return convolved_irradiance(diffuse_map(s, pre), n);
    }
    return vec3(0);
}

// The options' Fresnel ratio at cos_i for eta = n1 / n2.
float fresnel_ratio(const approx_options& o, float cos_i, float eta) {
    return o.fresnel == fresnel_model::schlick ? fresnel_schlick(cos_i, eta, o.fresnel_power)
                                               : fresnel_dielectric(cos_i, eta);
}

shading_vectors vectors_at(vec3 wo, vec3 n, vec3 etas, const approx_options& o) {
    shading_vectors v;
    vec3 i = -wo;  // the incident direction, as GLSL's reflect and refract take it
    v.reflected = i - 2 * dot(n, i) * n;
    float cos_i = dot(n, wo);
    for (int c = 0; c < 3; ++c) {
        v.refracted[size_t(c)] = glsl_refract(i, n, etas[c]);
        v.fresnel[c] = is_black(v.refracted[size_t(c)]) ? 1.0f  // all reflection
                                                        : fresnel_ratio(o, cos_i, etas[c]);
    }
    return v;
}

// How the reflection and refraction vectors change across the film, for filtered lookups.
struct vector_differentials {
    direction_differential reflected;
    std::array<direction_differential, 3> refracted;
};

// The lecture's refraction shader: mix(env(refract), env(reflect), F), channel by channel.
vec3 refraction_mapping(const env_lookup& env, const shading_vectors& v, const vector_differentials& dv) {
    vec3 reflected = env(v.reflected, dv.reflected), result;
    for (int c = 0; c < 3; ++c) {
        vec3 t = v.refracted[size_t(c)];
        float transmitted = is_black(t) ? 0 : env(normalize(t), dv.refracted[size_t(c)])[c];
        result[c] = transmitted * (1 - v.fresnel[c]) + reflected[c] * v.fresnel[c];
    }
    return result;
}

// --eval vertex: the vectors computed at the triangle's vertices, interpolated across it.
shading_vectors interpolated_vectors(const scene& s, const approx_frame& frame, const hit& h) {
    const auto& tri = s.meshes[size_t(h.mesh)].triangles[size_t(h.triangle)];
    const auto& at = frame.vertex_vectors[size_t(h.mesh)];
    float w[3] = {1 - h.u - h.v, h.u, h.v};
    shading_vectors v{};
    for (int k = 0; k < 3; ++k) {
        const shading_vectors& x = at[tri[size_t(k)]];
        v.reflected += x.reflected * w[k];
        for (int c = 0; c < 3; ++c) v.refracted[size_t(c)] += x.refracted[size_t(c)] * w[k];
        v.fresnel += x.fresnel * w[k];
    }
    v.reflected = length(v.reflected) > 0 ? normalize(v.reflected) : v.reflected;
    return v;
}

// The toon shader: three ramps, of n.v, n.L and (n.h)^s.
vec3 toon(const approx_options& o, const approx_precomputation& pre, const surface& sf, vec3 wo) {
    vec3 n = sf.ns, l = pre.toon_light, h = normalize(l + wo);
    float edge = ramp(o.toon.edge, std::max(0.0f, dot(n, wo)));
    float diffuse = ramp(o.toon.diffuse, std::max(0.0f, dot(n, l)));
    float specular = ramp(o.toon.specular, std::pow(std::max(0.0f, dot(n, h)), o.toon.shininess));
    return (sf.base_color * diffuse + vec3(specular)) * edge;
}

// The derivatives of n, the unit interpolated normal of sd or its opposite.
direction_differential normal_differential(const surface_differential& sd, vec3 n) {
    float side = dot(n, sd.ns) < 0 ? -1.0f : 1.0f;
    return {sd.dndx * side, sd.dndy * side};
}

// The derivatives of the vectors `v` of the lecture's shaders across the film: of GLSL's reflect
// and refract of the ray's direction about n (per pixel), or of their interpolation (per vertex).
vector_differentials differentiate_vectors(const approx_frame& frame, const hit& h, const shading_vectors& v,
                                           vec3 i, vec3 n, vec3 etas, const direction_differential& di,
                                           const surface_differential& sd, bool per_vertex) {
    vector_differentials out;
    if (per_vertex) {
        const auto& tri = frame.s.meshes[size_t(h.mesh)].triangles[size_t(h.triangle)];
        const auto& at = frame.vertex_vectors[size_t(h.mesh)];
        const shading_vectors &a = at[tri[0]], &b = at[tri[1]], &c = at[tri[2]];
        vec2 uv{h.u, h.v};
        out.reflected = interpolated_differential(a.reflected, b.reflected, c.reflected, uv, sd);
        for (size_t k = 0; k < 3; ++k)
            out.refracted[k] =
                interpolated_differential(a.refracted[k], b.refracted[k], c.refracted[k], uv, sd);
        return out;
    }
    direction_differential dn = normal_differential(sd, n);
    out.reflected = reflect_differential(i, n, di, dn);
    for (int c = 0; c < 3; ++c)
        if (!is_black(v.refracted[size_t(c)]))
            out.refracted[size_t(c)] = refract_differential(i, n, etas[c], di, dn);
    return out;
}

// What a sample's shading carries down its rays: the frame, the sample's stream, the tally of
// its primary material's lookups and rays (or none).
struct shading {
    const approx_frame& frame;
    sampler& rng;
    lookup_counts* tally;
};

vec3 shade_hit(const shading& c, const ray& r, const ray_differential& rd, const hit& h, int depth);

// The radiance arriving at a surface point from `dir`: the map's lookup `miss`, or, with
// secondary rays traced through the scene from the camera's hits, the scene along the ray (its hit
// shaded by the approximations, with map lookups alone: one bounce) and `miss` where it escapes.
vec3 incoming(const shading& c, const env_lookup& miss, vec3 p, vec3 ng, vec3 dir, const ray_differential& rd,
              int depth) {
    if (c.frame.options.secondary != secondary_rays::scene || depth > 0) return miss(dir, rd.d);
    ray r = spawn_ray(p, ng, dir);
    if (c.tally) c.tally->rays += 1;
    std::optional<hit> h = c.frame.accel.intersect(r);
    if (!h) return miss(dir, rd.d);
    return shade_hit(c, r, rd, *h, depth + 1);
}

// What reaches a glass surface's camera side along its refracted vector t
// (the entry's eta): t followed through the glass (the object alone, or the scene), refracting out
// with the transmitted share of the options' Fresnel or totally internally reflected, up to
// max_glass_segments; out of the glass, `incoming` along the exit direction.
vec3 through_glass(const shading& c, const env_lookup& env, const hit& entry, const surface& sf, vec3 t,
                   float eta, ray_differential rd) {
    const approx_frame& frame = c.frame;
    const approx_options& o = frame.options;
    const bool filtered = o.lookup.filter != lookup_filter::bilinear;
    const bool own = o.secondary == secondary_rays::object;
    const bvh& accel = own ? *frame.pre.own_object.at(entry.mesh) : frame.accel;
    vec3 p = sf.p, ng = sf.ng;
    float weight = 1;
    for (int segment = 0; segment < o.max_glass_segments; ++segment) {
        ray r = spawn_ray(p, ng, t);
        if (c.tally) c.tally->rays += 1;
        std::optional<hit> h = accel.intersect(r);
        if (!h) return weight * env(t, rd.d);  // an open mesh: out into the map
        if (own) h->mesh = entry.mesh;         // the object's scene has it alone
        const material& m = frame.s.materials[size_t(frame.s.meshes[size_t(h->mesh)].material)];
        if (m.type != material_type::dielectric) return weight * shade_hit(c, r, rd, *h, 1);
        surface at = make_surface(frame.s, *h, -t);
        bool leaving = dot(t, at.ns) > 0;
        vec3 n = leaving ? -at.ns : at.ns;  // facing against t
        float eta_here = leaving ? 1 / eta : eta;
        surface_differential sd{};
        direction_differential dn;
        if (filtered) {
            sd = hit_differential(frame.s, *h, r, rd);
            dn = normal_differential(sd, n);
        }
        vec3 out = glsl_refract(t, n, eta_here);
        if (is_black(out)) {  // total internal reflection: on inside
            if (c.tally) c.tally->internal_reflections += 1;
            rd = {sd.dpdx, sd.dpdy,
                  filtered ? reflect_differential(t, n, rd.d, dn) : direction_differential{}};
            t = reflect(-t, n), p = at.p, ng = at.ng;
            continue;
        }
        float cos_i = -dot(n, t);
        weight *= 1 - fresnel_ratio(o, cos_i, eta_here);
        ray_differential exit{
            sd.dpdx, sd.dpdy,
            filtered ? refract_differential(t, n, eta_here, rd.d, dn) : direction_differential{}};
        if (!leaving) {  // into glass again (a second object, or a concave one): on inside
            t = out, p = at.p, ng = at.ng, rd = exit;
            continue;
        }
        if (own) {  // the map, or the probe towards where the exit ray meets its proxy
            env_lookup from_exit = env;
            from_exit.origin = at.p;
            return weight * from_exit(out, exit.d);
        }
        return weight * incoming(c, env, at.p, at.ng, out, exit, 0);
    }
    return weight * env(t, rd.d);  // too many segments: the map along the last one
}

// With traced lights, the irradiance at a Lambertian surface from the map's dominant light and the
// scene's punctual lights, each seen through a shadow ray.
vec3 traced_light(const shading& c, const surface& sf) {
    const approx_frame& frame = c.frame;
    if (!frame.options.traced_lights) return vec3(0);
    vec3 e;
    auto add = [&](vec3 towards, vec3 irradiance, float distance) {
        float cos_theta = dot(sf.ns, towards);
        if (cos_theta <= 0 || dot(sf.ng, towards) <= 0) return;
        ray shadow = spawn_ray(sf.p, sf.ng, towards, distance);
        if (c.tally) c.tally->rays += 1;
        if (!frame.accel.occluded(shadow)) e += irradiance * cos_theta;
    };
    if (frame.pre.sun.found) add(frame.pre.sun.direction, frame.pre.sun.irradiance, INFINITY);
    for (const punctual_light& l : frame.s.lights) {
        if (l.type == punctual_light::kind::directional) {
            add(-l.direction, l.intensity, INFINITY);
        } else {
            vec3 to = l.position - sf.p;
            float d2 = dot(to, to);
            if (d2 > 0) add(to / std::sqrt(d2), l.intensity / d2, std::sqrt(d2));
        }
    }
    return e;
}

// The colour of ray r (its differentials rd) at its hit h: the material's trick; depth 0 for the
// camera's hits, 1 for a traced bounce's (shaded with map lookups alone, vectors per pixel).
vec3 shade_hit(const shading& c, const ray& r, const ray_differential& rd, const hit& h, int depth) {
    const approx_frame& frame = c.frame;
    const scene& s = frame.s;
    const approx_options& o = frame.options;
    const approx_precomputation& pre = frame.pre;
    const bool filtered = o.lookup.filter != lookup_filter::bilinear;
    vec3 wo = -r.direction;
    surface sf = make_surface(s, h, wo);
    const material& m = s.materials[size_t(s.meshes[size_t(h.mesh)].material)];
    // the map at infinity, or the mesh's local probe where its lookups read the map (its SH, a
    // Lambertian mesh's irradiance)
    auto probe = depth == 0 ? pre.probes.find(h.mesh) : pre.probes.end();
    const bool probed = probe != pre.probes.end() && m.type != material_type::lambertian &&
                        o.secondary != secondary_rays::scene;
    const bool diffuse_probe = probe != pre.probes.end() && m.type == material_type::lambertian;
    auto probe_lookup = [&](const envmap& map, const std::vector<envmap>& mips) {
        return env_lookup{map, mips, o.lookup, c.tally, &probe->second.geometry, sf.p};
    };
    const env_lookup env = probed ? probe_lookup(probe->second.map, probe->second.mips)
                                  : env_lookup{s.env, pre.env_mips, o.lookup, c.tally};
    if (o.style == shading_style::toon) {
        if (dot(wo, sf.ns) < 0) sf.ns = -sf.ns;
        return toon(o, pre, sf, wo);
    }
    surface_differential sd{};
    if (filtered) sd = hit_differential(s, h, r, rd);
    vec3 n_out = dot(wo, sf.ns) >= 0 ? sf.ns : -sf.ns;  // the lecture's shaders see the outside only
    vec3 ng_out = dot(wo, sf.ng) >= 0 ? sf.ng : -sf.ng;
    const vec3 etas = material_etas(m, o);
    // the lecture's vectors, and how they change across the film
    auto vectors = [&]() -> std::pair<shading_vectors, vector_differentials> {
        bool per_vertex = o.eval == evaluation::vertex && depth == 0;  // seen from the camera
        shading_vectors v = per_vertex ? interpolated_vectors(s, frame, h) : vectors_at(wo, n_out, etas, o);
        if (!filtered) return {v, {}};
        return {v, differentiate_vectors(frame, h, v, r.direction, n_out, etas, rd.d, sd, per_vertex)};
    };
    // a secondary ray from the hit, with its differentials
    auto from_here = [&](const direction_differential& d) { return ray_differential{sd.dpdx, sd.dpdy, d}; };
    switch (m.type) {
        case material_type::lambertian: {
            float ao = ambient_occlusion(s, frame.accel, o, pre, h, sf, c.rng);
            vec3 visibility(ao);
            if (o.ao_multibounce)
                for (int ch = 0; ch < 3; ++ch) visibility[ch] = gtao_multibounce(ao, sf.base_color[ch]);
            direction_differential dn = normal_differential(sd, sf.ns);
            const env_lookup map{pre.irradiance_map, pre.irradiance_mips, o.lookup, c.tally};
            const sh9& light = diffuse_probe ? probe->second.light : pre.light;
            const std::array<float, 3>& window = diffuse_probe ? probe->second.window : pre.window;
            vec3 diffuse =
                sf.base_color * inv_pi *
                (visibility * irradiance(s, o, pre, light, window, map, sf.ns, dn) + traced_light(c, sf));
            if (o.shading == lambertian_shading::diffuse) return diffuse;
            // ao+reflect: the lecture's sum, the reflection weighted by the Fresnel ratio
            auto [v, dv] = vectors();
            return diffuse +
                   v.fresnel * incoming(c, env, sf.p, ng_out, v.reflected, from_here(dv.reflected), depth);
        }
        case material_type::mirror: {
            auto [v, dv] = vectors();
            return sf.base_color *
                   incoming(c, env, sf.p, ng_out, v.reflected, from_here(dv.reflected), depth);
        }
        case material_type::glossy: {
            auto [v, dv] = vectors();
            const env_lookup glossy =
                probed ? probe_lookup(probe->second.glossy, probe->second.glossy_mips)
                       : env_lookup{pre.glossy.at(m.alpha),
                                    filtered ? pre.glossy_mips.at(m.alpha) : pre.env_mips, o.lookup, c.tally};
            return sf.base_color *
                   incoming(c, glossy, sf.p, ng_out, v.reflected, from_here(dv.reflected), depth);
        }
        case material_type::dielectric: {
            auto [v, dv] = vectors();
            if (o.secondary == secondary_rays::environment || depth > 0)
                return refraction_mapping(env, v, dv) * sf.base_color;
            // the reflection one bounce (object: the map), the refraction through the glass
            vec3 reflected = o.secondary == secondary_rays::scene
                                 ? incoming(c, env, sf.p, ng_out, v.reflected, from_here(dv.reflected), depth)
                                 : env(v.reflected, dv.reflected);
            vec3 result, chain;
            float chain_eta = 0;  // the eta `chain` was followed with (0: none yet)
            for (int ch = 0; ch < 3; ++ch) {
                vec3 t = v.refracted[size_t(ch)];
                float through = 0;
                if (!is_black(t)) {
                    if (etas[ch] != chain_eta) {  // one chain for the channels that share an eta
                        chain = through_glass(c, env, h, sf, normalize(t), etas[ch],
                                              from_here(dv.refracted[size_t(ch)]));
                        chain_eta = etas[ch];
                    }
                    through = chain[ch];
                }
                result[ch] = through * (1 - v.fresnel[ch]) + reflected[ch] * v.fresnel[ch];
            }
            return result * sf.base_color;
        }
    }
    return vec3(0);
}

// The colour of camera ray r, given what it hits; `counts` (per material, the background last),
// where given, tallies the lookups and rays.
vec3 shade_sample(const approx_frame& frame, const ray& r, const std::optional<hit>& h, sampler& rng,
                  std::vector<lookup_counts>* counts = nullptr) {
    const scene& s = frame.s;
    const int material_index = h ? s.meshes[size_t(h->mesh)].material : int(s.materials.size());
    lookup_counts* tally = counts ? &(*counts)[size_t(material_index)] : nullptr;
    if (tally) tally->samples += 1;
    ray_differential rd{};  // of the camera ray, where lookups are filtered
    if (frame.options.lookup.filter != lookup_filter::bilinear)
        rd.d =
            camera_ray_differential(s.camera, s.film, r.direction, frame.tan_half_fov, 1 / float(frame.grid));
    shading c{frame, rng, tally};
    if (!h) return env_lookup{s.env, frame.pre.env_mips, frame.options.lookup, tally}(r.direction, rd.d);
    return shade_hit(c, r, rd, *h, 0);
}

}  // namespace

const envmap& diffuse_map(const scene& s, const approx_precomputation& pre) {
    return pre.rest.texels.empty() ? s.env : pre.rest;
}

float ramp(const std::vector<float>& values, float t) {
    if (values.empty()) return 1;
    int i = std::clamp(int(t * float(values.size())), 0, int(values.size()) - 1);
    return values[size_t(i)];
}

std::vector<float> load_ramp(const std::string& path) {
    image img = read_image(path);
    std::vector<float> values(size_t(img.width));
    for (int x = 0; x < img.width; ++x) values[size_t(x)] = img.at(x, img.height / 2, 0);
    return values;
}

vec3 material_etas(const material& m, const approx_options& o) {
    vec3 etas = o.etas ? *o.etas : vec3(o.eta ? *o.eta : 1 / m.ior);
    if (!o.etas && !o.eta && m.abbe > 0)
        for (int c = 0; c < 3; ++c)
            etas[c] = 1 / ior_at_wavelength(m.ior, m.abbe, channel_wavelengths_nm[size_t(c)]);
    return etas;
}

vec3 glsl_refract(vec3 i, vec3 n, float eta) {
    float d = dot(n, i), k = 1 - eta * eta * (1 - d * d);
    if (k < 0) return vec3(0);
    return eta * i - (eta * d + std::sqrt(k)) * n;
}

approx_precomputation precompute_approx(const scene& s, const bvh& accel, const approx_options& o,
                                        const std::vector<int>& shaded) {
    approx_precomputation pre;
    auto will_shade = [&](int material) {
        return shaded.empty() || std::find(shaded.begin(), shaded.end(), material) != shaded.end();
    };
    auto start = stopwatch_clock::now();
    if (o.traced_lights) {
        light_split split = split_dominant_light(s.env);
        pre.sun = split.light;
        if (split.light.found) pre.rest = std::move(split.rest);
    }
    pre.light = project_sh9(diffuse_map(s, pre));
    pre.window = sh9_window_weights(pre.light, o.window);
    pre.seconds_sh_projection = seconds_since(start);
    // the toon shader's light: the scene's directional light, else the environment's dominant
    // direction, the luminance of the SH band-1 vector (its coefficients of x, y, z)
    pre.toon_light = {0, 1, 0};
    auto sun = std::find_if(s.lights.begin(), s.lights.end(), [](const punctual_light& l) {
        return l.type == punctual_light::kind::directional;
    });
    if (sun != s.lights.end()) {
        pre.toon_light = -sun->direction;
    } else {
        vec3 band1{luminance(pre.light.coefficients[1]), luminance(pre.light.coefficients[2]),
                   luminance(pre.light.coefficients[3])};
        if (length(band1) > 0) pre.toon_light = normalize(band1);
    }
    const bool lecture = o.style == shading_style::lecture;  // the toon shader needs neither AO nor maps
    if (lecture && o.irradiance == irradiance_source::map) {
        start = stopwatch_clock::now();
        pre.irradiance_map = convolve_irradiance(diffuse_map(s, pre), 128, 64);
        pre.seconds_convolution = seconds_since(start);
    }
    if (lecture && o.ao == ao_source::vertex) {
        start = stopwatch_clock::now();
        ao_bake_options bake;
        bake.rays = o.ao_rays;
        bake.seed = o.seed;
        for (int i = 0; i < int(s.meshes.size()); ++i) {  // only Lambertian shading reads AO
            int material = s.meshes[size_t(i)].material;
            bool diffuse =
                s.materials[size_t(material)].type == material_type::lambertian && will_shade(material);
            pre.vertex_ao.push_back(diffuse ? bake_vertex_ao(s, accel, i, bake) : std::vector<float>{});
        }
        pre.seconds_ao_bake = seconds_since(start);
    }
    start = stopwatch_clock::now();
    for (int i = 0; i < int(s.materials.size()); ++i) {
        const material& m = s.materials[size_t(i)];
        if (lecture && m.type == material_type::glossy && will_shade(i) && !pre.glossy.count(m.alpha))
            pre.glossy.emplace(m.alpha, prefilter_glossy(s.env, m.alpha));
    }
    pre.seconds_glossy_prefilter = seconds_since(start);
    if (lecture) {
        make_mip_chains(s, o, pre);
        make_glass_object_bvhs(s, o, pre);
        make_reflection_probes(s, o, pre);
    }
    return pre;
}

void make_reflection_probes(const scene& s, const approx_options& o, approx_precomputation& pre) {
    if (o.probes.projection == probe_projection::none && !o.probes.diffuse) return;
    auto start = stopwatch_clock::now();
    const std::array<vec3, 2> bounds = scene_bounds(s);
    const bool rendered = !pre.probes.empty();  // made before (the study's store): projected anew
    for (int i = 0; i < int(s.meshes.size()); ++i) {
        const material& m = s.materials[size_t(s.meshes[size_t(i)].material)];
        const bool diffuse = m.type == material_type::lambertian;
        if (diffuse ? !o.probes.diffuse : o.probes.projection == probe_projection::none) continue;
        // a flat mesh (a floor, a wall) keeps the map's SH: its centre lies on it, where no probe
        // of what it sees can stand
        if (diffuse && is_flat(s.meshes[size_t(i)])) continue;
        local_probe& probe = pre.probes[i];
        probe.geometry = {o.probes.projection, mesh_centre(s.meshes[size_t(i)]), bounds};
        if (!rendered) {
            probe.map = render_probe(s, probe.geometry.centre, i, o.probes.face_size, o.probes.spp, o.seed);
            if (m.type == material_type::glossy) probe.glossy = prefilter_glossy(probe.map, m.alpha);
            if (diffuse) {
                probe.light = project_sh9(probe.map);
                probe.window = sh9_window_weights(probe.light, o.window);
            }
        }
        if (o.lookup.filter != lookup_filter::bilinear && probe.mips.empty() && !diffuse) {
            probe.mips = coarser_mip_levels(probe.map);
            if (m.type == material_type::glossy) probe.glossy_mips = coarser_mip_levels(probe.glossy);
        }
    }
    pre.seconds_probes = seconds_since(start);
}

void make_glass_object_bvhs(const scene& s, const approx_options& o, approx_precomputation& pre) {
    if (o.secondary != secondary_rays::object) return;
    for (int i = 0; i < int(s.meshes.size()); ++i) {
        if (s.materials[size_t(s.meshes[size_t(i)].material)].type != material_type::dielectric) continue;
        scene alone;  // the mesh and its material; Embree keeps its own copy of the geometry
        alone.meshes = {s.meshes[size_t(i)]};
        alone.meshes[0].material = 0;
        alone.materials = {s.materials[size_t(s.meshes[size_t(i)].material)]};
        pre.own_object[i] = std::make_shared<const bvh>(alone);
    }
}

void make_mip_chains(const scene& s, const approx_options& o, approx_precomputation& pre) {
    if (o.lookup.filter == lookup_filter::bilinear) return;
    auto start = stopwatch_clock::now();
    pre.env_mips = coarser_mip_levels(s.env);
    if (!pre.irradiance_map.texels.empty()) pre.irradiance_mips = coarser_mip_levels(pre.irradiance_map);
    for (const auto& [alpha, map] : pre.glossy) pre.glossy_mips[alpha] = coarser_mip_levels(map);
    pre.seconds_mip_chains = seconds_since(start);
}

approx_frame begin_frame(const scene& s, const bvh& accel, const approx_options& o,
                         const approx_precomputation& pre) {
    approx_frame frame{s, accel, o, pre, {}, std::tan(s.camera.yfov / 2), 0};
    if (o.lookup.filter != lookup_filter::bilinear) {
        frame.grid = int(std::lround(std::sqrt(double(o.spp))));
        if (frame.grid * frame.grid != o.spp)
            throw error("--spp",
                        fmt::format("{} is no square: --lookup {} samples a k x k grid over the pixel, as "
                                    "a GPU supersamples (1, 4, 9, 16, ...)",
                                    o.spp, to_string(o.lookup.filter)));
    }
    if (o.style == shading_style::lecture && o.eval == evaluation::vertex)
        for (const mesh& m : s.meshes) {
            // what the vertex shader computes, seen from the camera
            const material& mat = s.materials[size_t(m.material)];
            std::vector<vec3> normals = vertex_normals(m);
            std::vector<shading_vectors>& at = frame.vertex_vectors.emplace_back(m.positions.size());
            for (size_t v = 0; v < m.positions.size(); ++v) {
                vec3 wo = normalize(s.camera.position - m.positions[v]);
                vec3 n = dot(wo, normals[v]) >= 0 ? normals[v] : -normals[v];
                at[v] = vectors_at(wo, n, material_etas(mat, o), o);
            }
        }
    return frame;
}

namespace {

// Sample i's camera ray: the ground truth's, through the film point of draw 0 of the pixel's
// stream; or, with filtered lookups, through the centre of cell i of the k x k grid over the pixel
// (draw 0 still taken, so that what follows reads the same draws).
ray sample_ray(const approx_frame& frame, sampler& pixel, int x, int y, int i) {
    ray r = camera_ray(frame.s, pixel, x, y, frame.tan_half_fov);
    if (frame.grid == 0) return r;
    const float k = float(frame.grid);
    float fx = (float(i % frame.grid) + 0.5f) / k, fy = (float(i / frame.grid) + 0.5f) / k;
    r.direction =
        camera_direction(frame.s.camera, frame.s.film, float(x) + fx, float(y) + fy, frame.tan_half_fov);
    return r;
}

// The pixels of a block of up to 4 x 4, each sample's camera rays traced as one coherent packet:
// the same hits as one by one, so the same colours as shade_pixel, in the same order of sums.
void shade_block(const approx_frame& frame, int x0, int y0, image& beauty) {
    const scene& s = frame.s;
    const approx_options& o = frame.options;
    constexpr int side = 4;
    static_assert(side * side == bvh::packet_size);
    std::array<ray, bvh::packet_size> rays;
    std::array<bool, bvh::packet_size> active{};
    std::array<std::optional<hit>, bvh::packet_size> hits;
    std::array<sampler, bvh::packet_size> samplers;
    std::array<vec3, bvh::packet_size> sums{};
    int xs[bvh::packet_size], ys[bvh::packet_size];
    uint64_t pixels[bvh::packet_size];  // pixel_stream()
    size_t n = 0;
    for (int y = y0; y < std::min(y0 + side, s.film.height); ++y)
        for (int x = x0; x < std::min(x0 + side, s.film.width); ++x) {
            xs[n] = x, ys[n] = y, active[n] = true;
            pixels[n++] = pixel_stream(x, y, s.film.width);
        }
    for (int i = 0; i < o.spp; ++i) {
        // pixel_sampler's streams, their film points (draw 0) made together, in SIMD where the
        // CPU has it; the per-pixel AO's draw, where it is used, comes later on its own
        sampler::make_batch(o.seed, std::span(pixels, n), uint32_t(i), samplers, 1);
        for (size_t k = 0; k < n; ++k) rays[k] = sample_ray(frame, samplers[k], xs[k], ys[k], i);
        frame.accel.intersect(std::span(rays).first(n), std::span(active).first(n), hits, true);
        for (size_t k = 0; k < n; ++k) sums[k] += shade_sample(frame, rays[k], hits[k], samplers[k]);
    }
    for (size_t k = 0; k < n; ++k) {
        vec3 c = sums[k] / float(o.spp);
        for (int ch = 0; ch < 3; ++ch) beauty.at(xs[k], ys[k], ch) = c[ch];
    }
}

}  // namespace

namespace {

// A pixel's colour, its samples' rays traced one at a time; `counts`, where given, tallies them.
vec3 pixel_colour(const approx_frame& frame, int x, int y, std::vector<lookup_counts>* counts) {
    const scene& s = frame.s;
    const approx_options& o = frame.options;
    vec3 sum;
    for (int i = 0; i < o.spp; ++i) {
        sampler pixel = pixel_sampler(o.seed, x, y, s.film.width, uint32_t(i));
        ray r = sample_ray(frame, pixel, x, y, i);
        sum += shade_sample(frame, r, frame.accel.intersect(r), pixel, counts);
    }
    return sum / float(o.spp);
}

}  // namespace

vec3 shade_pixel(const approx_frame& frame, int x, int y) {
    return pixel_colour(frame, x, y, nullptr);
}

void render_frame(const approx_frame& frame, image& beauty) {
    constexpr int side = 4;
    int blocks_x = (beauty.width + side - 1) / side, blocks_y = (beauty.height + side - 1) / side;
    tbb::parallel_for(tbb::blocked_range<int>(0, blocks_x * blocks_y), [&](const tbb::blocked_range<int>& r) {
        for (int b = r.begin(); b != r.end(); ++b)
            shade_block(frame, (b % blocks_x) * side, (b / blocks_x) * side, beauty);
    });
}

std::vector<lookup_counts> count_lookups(const approx_frame& frame) {
    const scene& s = frame.s;
    tbb::combinable<std::vector<lookup_counts>> per_thread(
        [&] { return std::vector<lookup_counts>(s.materials.size() + 1); });
    tbb::parallel_for(tbb::blocked_range<int>(0, s.film.height), [&](const tbb::blocked_range<int>& rows) {
        std::vector<lookup_counts>& counts = per_thread.local();
        for (int y = rows.begin(); y != rows.end(); ++y)
            for (int x = 0; x < s.film.width; ++x) pixel_colour(frame, x, y, &counts);
    });
    std::vector<lookup_counts> total(s.materials.size() + 1);
    per_thread.combine_each([&](const std::vector<lookup_counts>& counts) {
        for (size_t m = 0; m < total.size(); ++m) {
            total[m].samples += counts[m].samples;
            total[m].lookups += counts[m].lookups;
            total[m].probes += counts[m].probes;
            total[m].rays += counts[m].rays;
            total[m].internal_reflections += counts[m].internal_reflections;
        }
    });
    return total;
}

approx_result render_approx(const scene& s, const bvh& accel, const approx_options& o) {
    approx_result result;
    approx_precomputation pre = precompute_approx(s, accel, o);
    result.seconds_sh_projection = pre.seconds_sh_projection;
    result.seconds_convolution = pre.seconds_convolution;
    result.seconds_ao_bake = pre.seconds_ao_bake;
    result.seconds_glossy_prefilter = pre.seconds_glossy_prefilter;
    result.seconds_mip_chains = pre.seconds_mip_chains;
    result.seconds_probes = pre.seconds_probes;

    auto start = stopwatch_clock::now();  // per frame: the vertex stage and the pixels
    approx_frame frame = begin_frame(s, accel, o, pre);
    int width = s.film.width, height = s.film.height;
    result.beauty = image(width, height, 3);
    render_frame(frame, result.beauty);
    result.seconds_shading = seconds_since(start);
    return result;
}

}  // namespace iblab
