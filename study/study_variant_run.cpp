// Running a variant: its precomputation, its frames timed, its work counted as a GPU would do it,
// and its errors against the reference.
//
// The GPU cost model (work per shaded sample, independent of this CPU). Counted per material from
// the variant's settings, then averaged over the film with the coverage of the reference's
// material_id layer (background and mixed edge pixels: one environment lookup):
//   environment lookups: a bilinear texture fetch (background 1; Lambertian with an irradiance map
//     1, with exact E every texel of the map; mirror and glossy 1; glass 1 reflected + 3 refracted,
//     1 + 1 with one eta); a filtered lookup is two fetches (two mip levels) per probe, at the
//     mean number of probes the frame's lookups of that material took (count_lookups);
//   SH terms: 9 for the 9-term irradiance;
//   interpolated attributes: scalars interpolated across the triangle (the normal 3, plus the
//     position 3 where the view vector is needed per pixel; per-vertex AO 1; per-vertex vectors:
//     the reflected vector 3, for glass also one refracted vector 3 and one Fresnel ratio 1 per eta);
//   AO rays: rays traced per sample (per-pixel AO);
//   traced rays: secondary rays traced per sample (reflections and refractions traced through the
//     glass object or the scene), the mean the frame's samples of that material traced
//     (count_lookups); the lookups they lead to count as environment lookups, measured likewise;
//   ALU: reflect 6, refract 12 and Schlick 6 or exact Fresnel 24 per eta, GTAO's cubic 12.
//   total = env_lookups + sh_terms / 4 + interpolated_attributes / 8 + alu / 16
//           + 20 (ao_rays + traced_rays),
// i.e. in bilinear fetches: an SH term is a 3-channel multiply-add with its basis polynomial (about a
// quarter of a lookup), an interpolated scalar an eighth, an ALU op a sixteenth, a ray a short BVH
// walk of about twenty fetches.
#include <fmt/core.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "approx/ao_bake.h"
#include "approx/glossy_prefilter.h"
#include "approx/irradiance_convolve.h"
#include "core/stopwatch.h"
#include "study/study_variants.h"

namespace iblab {

namespace {

gpu_cost sample_cost(const scene& s, material_type type, const approx_options& o, bool one_eta) {
    gpu_cost c;
    const bool vertex = o.eval == evaluation::vertex;
    switch (type) {
        case material_type::lambertian:
            c.interpolated_attributes = 3;
            if (o.irradiance == irradiance_source::sh9) c.sh_terms = 9;
            if (o.irradiance == irradiance_source::map) c.env_lookups = 1;
            if (o.irradiance == irradiance_source::exact) c.env_lookups = double(s.env.texel_count());
            if (o.ao == ao_source::vertex) c.interpolated_attributes += 1;
            if (o.ao == ao_source::pixel) c.ao_rays = o.ao_rays;
            if (o.ao_multibounce && o.ao != ao_source::none) c.alu += 12;
            break;
        case material_type::mirror:
        case material_type::glossy:
            c.env_lookups = 1;
            c.interpolated_attributes = vertex ? 3 : 6;
            c.alu = vertex ? 0 : 6;
            break;
        case material_type::dielectric: {
            double etas = one_eta ? 1 : 3;
            c.env_lookups = 1 + etas;
            c.interpolated_attributes = vertex ? 3 + 4 * etas : 6;
            c.alu = vertex ? 0 : 6 + etas * (12 + (o.fresnel == fresnel_model::exact ? 24 : 6));
            break;
        }
    }
    return c;
}

void add_total(gpu_cost& c) {
    c.total = c.env_lookups + c.sh_terms / 4 + c.interpolated_attributes / 8 + c.alu / 16 +
              20 * (c.ao_rays + c.traced_rays);
}

// What the precomputation holds, in bytes (float32 RGB maps, a float per vertex of AO; with
// filtered lookups the maps' mip chains too, the environment's included).
size_t precompute_bytes(const scene& s, const approx_precomputation& pre, const variant_settings& v,
                        bool lambertian) {
    size_t bytes = 0;
    const approx_options& o = v.approx;
    if (lambertian && o.irradiance == irradiance_source::sh9) bytes += 9 * 3 * sizeof(float);
    if (lambertian && o.irradiance == irradiance_source::map)
        bytes += size_t(v.map_width) * size_t(v.map_height) * 3 * sizeof(float);
    for (const std::vector<float>& ao : pre.vertex_ao) bytes += ao.size() * sizeof(float);
    for (const auto& [alpha, map] : pre.glossy) bytes += map.texels.size() * 3 * sizeof(float);
    auto chain_bytes = [](const std::vector<envmap>& levels) {
        size_t n = 0;
        for (const envmap& l : levels) n += l.texels.size() * 3 * sizeof(float);
        return n;
    };
    bytes += chain_bytes(pre.env_mips) + chain_bytes(pre.irradiance_mips);
    for (const auto& [mesh, probe] : pre.probes)
        bytes += (probe.map.texels.size() + probe.glossy.texels.size()) * 3 * sizeof(float) +
                 chain_bytes(probe.mips) + chain_bytes(probe.glossy_mips);
    for (const auto& [alpha, levels] : pre.glossy_mips) bytes += chain_bytes(levels);
    (void)s;
    return bytes;
}

// The variant's precomputation, its maps and bakes taken from the store (made once per scene);
// `seconds` is what making the pieces this variant needs took.
approx_precomputation precompute(const scene& s, const bvh& accel, const approx_options& o,
                                 const variant_settings& v, precompute_store& store, double& seconds) {
    auto has = [&](material_type t) {
        return std::any_of(s.materials.begin(), s.materials.end(),
                           [&](const material& m) { return m.type == t; });
    };
    approx_options bare = o;  // the SH projection and the toon light only
    bare.ao = ao_source::none;
    bare.irradiance = irradiance_source::sh9;
    bare.lookup = {};
    bare.secondary = secondary_rays::environment;
    bare.probes = {};
    approx_precomputation pre = precompute_approx(s, accel, bare, {-1});
    const bool lecture = o.style == shading_style::lecture;
    seconds = has(material_type::lambertian) && o.irradiance == irradiance_source::sh9
                  ? pre.seconds_sh_projection
                  : 0;
    if (lecture && o.irradiance == irradiance_source::map) {
        auto key = std::tuple{v.map_width, v.map_height, !pre.rest.texels.empty()};
        if (!store.irradiance_maps.count(key)) {
            auto start = stopwatch_clock::now();
            envmap map = convolve_irradiance(diffuse_map(s, pre), v.map_width, v.map_height);
            store.irradiance_maps[key] = {std::move(map), seconds_since(start)};
        }
        pre.irradiance_map = store.irradiance_maps[key].first;
        seconds += store.irradiance_maps[key].second;
    }
    if (lecture && o.ao == ao_source::vertex) {
        if (!store.vertex_ao.count(o.ao_rays)) {
            auto start = stopwatch_clock::now();
            ao_bake_options bake;
            bake.rays = o.ao_rays;
            bake.seed = o.seed;
            std::vector<std::vector<float>> ao;
            for (int i = 0; i < int(s.meshes.size()); ++i) {  // only Lambertian shading reads AO
                bool diffuse =
                    s.materials[size_t(s.meshes[size_t(i)].material)].type == material_type::lambertian;
                ao.push_back(diffuse ? bake_vertex_ao(s, accel, i, bake) : std::vector<float>{});
            }
            store.vertex_ao[o.ao_rays] = {std::move(ao), seconds_since(start)};
        }
        pre.vertex_ao = store.vertex_ao[o.ao_rays].first;
        seconds += store.vertex_ao[o.ao_rays].second;
    }
    if (lecture && has(material_type::glossy)) {
        auto key = std::pair{v.glossy_width, v.glossy_height};
        if (!store.glossy.count(key)) {
            auto start = stopwatch_clock::now();
            std::map<float, envmap> maps;
            for (const material& m : s.materials)
                if (m.type == material_type::glossy && !maps.count(m.alpha))
                    maps.emplace(m.alpha, prefilter_glossy(s.env, m.alpha, v.glossy_width, v.glossy_height));
            store.glossy[key] = {std::move(maps), seconds_since(start)};
        }
        pre.glossy = store.glossy[key].first;
        seconds += store.glossy[key].second;
    }
    if (lecture) {
        make_mip_chains(s, o, pre);
        seconds += pre.seconds_mip_chains;
        make_glass_object_bvhs(s, o, pre);
        if (o.probes.projection != probe_projection::none || o.probes.diffuse) {
            auto key = std::tuple{o.probes.face_size, o.probes.spp, o.probes.diffuse,
                                  o.probes.projection != probe_projection::none};
            if (!store.probes.count(key)) {
                make_reflection_probes(s, o, pre);
                store.probes[key] = {pre.probes, pre.seconds_probes};
            } else {
                pre.probes = store.probes[key].first;
                make_reflection_probes(s, o, pre);
            }
            seconds += store.probes[key].second;
        }
    }
    return pre;
}

image shade_frame(const approx_frame& frame) {
    const int width = frame.s.film.width, height = frame.s.film.height;
    image out(width, height, 3);
    tbb::parallel_for(tbb::blocked_range<int>(0, height), [&](const tbb::blocked_range<int>& rows) {
        for (int y = rows.begin(); y != rows.end(); ++y)
            for (int x = 0; x < width; ++x) {
                vec3 c = shade_pixel(frame, x, y);
                for (int k = 0; k < 3; ++k) out.at(x, y, k) = c[k];
            }
    });
    return out;
}

}  // namespace

image render_variant(const scene& s, const bvh& accel, const variant_settings& v,
                     const std::optional<fresnel_fit_summary>& fit, precompute_store& store) {
    approx_options o = effective_options(s, v, fit);
    double seconds = 0;
    approx_precomputation pre = precompute(s, accel, o, v, store, seconds);
    return shade_frame(begin_frame(s, accel, o, pre));
}

variant_result run_variant(const scene& s, const bvh& accel, const variant_spec& spec,
                           const study_reference& ref, const std::vector<material_coverage>& seen,
                           const std::optional<fresnel_fit_summary>& fit, precompute_store& store,
                           int repeats) {
    variant_result r;
    r.spec = spec;
    approx_options o = effective_options(s, spec.settings, fit);
    approx_precomputation pre = precompute(s, accel, o, spec.settings, store, r.precompute_seconds);
    bool lambertian = std::any_of(seen.begin(), seen.end(), [](const material_coverage& m) {
        return m.type == material_type::lambertian;
    });
    r.precompute_bytes = precompute_bytes(s, pre, spec.settings, lambertian);

    // per frame: the vertex stage and the pixels, the median of the repeats
    std::vector<double> times;
    for (int i = 0; i < std::max(1, repeats); ++i) {
        auto start = stopwatch_clock::now();
        approx_frame frame = begin_frame(s, accel, o, pre);
        r.beauty = shade_frame(frame);
        times.push_back(seconds_since(start));
    }
    std::sort(times.begin(), times.end());
    r.frame_seconds = times[times.size() / 2];
    r.frame_seconds_repeats = int(times.size());

    // the GPU's work: per material, then the film's mean
    // measured where the settings alone cannot say: filtered lookups' probes, traced rays and
    // the lookups their hits make
    const bool traced = o.secondary != secondary_rays::environment;
    const bool filtered = o.lookup.filter != lookup_filter::bilinear;
    std::vector<lookup_counts> counts;
    if (filtered || traced) counts = count_lookups(begin_frame(s, accel, o, pre));
    auto measured = [&](gpu_cost& c, size_t material) {
        if (counts.empty() || counts[material].samples == 0) return;
        const lookup_counts& n = counts[material];
        double per_sample = 1 / double(n.samples);
        if (traced) c.env_lookups = double(n.lookups) * per_sample;
        if (filtered && n.lookups > 0) c.env_lookups *= 2 * double(n.probes) / double(n.lookups);
        c.traced_rays = double(n.rays) * per_sample;
    };
    const double pixels = double(s.film.width) * s.film.height;
    double covered = 0;
    for (const material_coverage& m : seen) {
        gpu_cost c = sample_cost(s, m.type, o, spec.settings.one_eta);
        measured(c, size_t(m.index));
        add_total(c);
        r.material_cost[m.name] = c;
        double f = double(m.pixels) / pixels;
        covered += f;
        r.cost.env_lookups += f * c.env_lookups;
        r.cost.sh_terms += f * c.sh_terms;
        r.cost.interpolated_attributes += f * c.interpolated_attributes;
        r.cost.ao_rays += f * c.ao_rays;
        r.cost.traced_rays += f * c.traced_rays;
        r.cost.alu += f * c.alu;
    }
    gpu_cost background;  // one lookup
    background.env_lookups = 1;
    measured(background, s.materials.size());
    r.cost.env_lookups += (1 - covered) * background.env_lookups;
    add_total(r.cost);

    metric_maps maps = compute_metric_maps(r.beauty, ref.average);
    r.flip_map = maps.flip.error;
    pixel_mask objects = object_mask(ref.material_id);
    r.overall = measure_errors(r.beauty, ref.half_a, ref.half_b, ref.average, maps, objects);
    for (const material_coverage& m : seen)
        r.per_material[m.name] = measure_errors(r.beauty, ref.half_a, ref.half_b, ref.average, maps,
                                                material_mask(ref.material_id, m.index));
    return r;
}

}  // namespace iblab
