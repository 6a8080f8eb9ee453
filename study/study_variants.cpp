// Which variants a scene gets, and what they are called.
#include "study/study_variants.h"

#include <fmt/core.h>

#include <algorithm>

#include "approx/dominant_light.h"
#include "fit/fresnel_fit.h"
#include "fit/glass_angles.h"
#include "renderer/render.h"

namespace iblab {

namespace {

struct seen_kinds {
    bool lambertian = false, mirror = false, glass = false, glossy = false, dispersion = false;
};

seen_kinds kinds_of(const scene& s, const std::vector<material_coverage>& seen) {
    seen_kinds k;
    for (const material_coverage& m : seen) {
        k.lambertian |= m.type == material_type::lambertian;
        k.mirror |= m.type == material_type::mirror;
        k.glass |= m.type == material_type::dielectric;
        k.glossy |= m.type == material_type::glossy;
        k.dispersion |= m.type == material_type::dielectric && s.materials[size_t(m.index)].abbe > 0;
    }
    return k;
}

const char* window_name(sh_window w) {
    switch (w) {
        case sh_window::none: return "none";
        case sh_window::hann: return "hann";
        case sh_window::lanczos: return "lanczos";
        case sh_window::non_negative: return "non-negative";
    }
    return "?";
}

}  // namespace

std::vector<material_coverage> material_coverages(const scene& s, const image& material_id) {
    std::vector<material_coverage> out;
    for (int i = 0; i < int(s.materials.size()); ++i) {
        size_t n = size_t(std::count(material_id.data.begin(), material_id.data.end(), float(i)));
        if (n > 0) out.push_back({i, s.materials[size_t(i)].name, s.materials[size_t(i)].type, n});
    }
    return out;
}

std::optional<fresnel_fit_summary> fit_scene_fresnel(const scene& s, const bvh& accel) {
    auto glass = std::find_if(s.materials.begin(), s.materials.end(),
                              [](const material& m) { return m.type == material_type::dielectric; });
    if (glass == s.materials.end()) return std::nullopt;
    glass_angles angles = scene_glass_angles(s, accel, false);
    if (angles.cosines.empty()) return std::nullopt;
    fresnel_fit_options o;
    o.ior = glass->ior;
    o.measure = angle_measure::histogram;
    o.cos_histogram = cos_histogram(angles.cosines, 32);
    fresnel_fit_result r = fit_fresnel(o);
    return fresnel_fit_summary{glass->ior, r.eta, r.power, r.rms_before, r.rms_after, angles.glass_pixels};
}

variant_spec describe_variant(const scene& s, const std::vector<material_coverage>& seen,
                              const variant_settings& v, const std::string& group) {
    seen_kinds k = kinds_of(s, seen);
    const approx_options& o = v.approx;
    std::vector<std::string> id, label;
    if (k.lambertian) {
        switch (o.irradiance) {
            case irradiance_source::sh9:
                id.push_back(
                    fmt::format("sh9-{}{}", window_name(o.window), o.probes.diffuse ? "-probes" : ""));
                label.push_back(fmt::format("9-term SH ({}){}", window_name(o.window),
                                            o.probes.diffuse ? " of local probes" : ""));
                break;
            case irradiance_source::map:
                id.push_back(fmt::format("map-{}x{}", v.map_width, v.map_height));
                label.push_back(fmt::format("irradiance map {}x{}", v.map_width, v.map_height));
                break;
            case irradiance_source::exact:
                id.push_back("exact-e");
                label.push_back("exact irradiance");
                break;
        }
        if (o.traced_lights) {
            id.push_back("traced-lights");
            label.push_back("dominant light with traced shadows");
        }
        std::string bounce = o.ao_multibounce ? "-gtao" : "",
                    bounce_label = o.ao_multibounce ? ", GTAO multi-bounce" : "";
        switch (o.ao) {
            case ao_source::vertex:
                id.push_back(fmt::format("ao-vertex-{}{}", o.ao_rays, bounce));
                label.push_back(fmt::format("AO per vertex ({} rays{})", o.ao_rays, bounce_label));
                break;
            case ao_source::pixel:
                id.push_back(fmt::format("ao-pixel-{}{}", o.ao_rays, bounce));
                label.push_back(fmt::format("AO per pixel ({} rays{})", o.ao_rays, bounce_label));
                break;
            case ao_source::none:
                id.push_back("ao-none");
                label.push_back("no AO");
                break;
        }
    }
    if (k.glass) {
        if (o.fresnel == fresnel_model::exact) {
            id.push_back("fresnel-exact");
            label.push_back("exact Fresnel");
        } else if (v.fitted_fresnel) {
            id.push_back("schlick-fit");
            label.push_back("Schlick fitted");
        } else {
            id.push_back(fmt::format("schlick-{:g}", o.fresnel_power));
            label.push_back(fmt::format("Schlick p = {:g}", o.fresnel_power));
        }
        if (k.dispersion) {
            id.push_back(v.one_eta ? "one-eta" : "three-etas");
            label.push_back(v.one_eta ? "one eta" : "three etas");
        }
    }
    if (k.glossy) {
        id.push_back(fmt::format("glossy-{}x{}", v.glossy_width, v.glossy_height));
        label.push_back(fmt::format("glossy map {}x{}", v.glossy_width, v.glossy_height));
    }
    if (k.mirror || k.glass || k.glossy) {
        id.push_back(o.eval == evaluation::vertex ? "vertex" : "pixel");
        label.push_back(o.eval == evaluation::vertex ? "vectors per vertex" : "vectors per pixel");
    }
    if (o.secondary == secondary_rays::object) {
        id.push_back("glass-traced");
        label.push_back("refraction through the glass object");
    } else if (o.secondary == secondary_rays::scene) {
        id.push_back("scene-traced");
        label.push_back("reflections and refractions traced one bounce");
    }
    if (o.probes.projection != probe_projection::none && o.secondary != secondary_rays::scene) {
        id.push_back(fmt::format("probe-{}-{}", to_string(o.probes.projection), o.probes.face_size));
        label.push_back(fmt::format("local probes {}x{} ({})", o.probes.face_size, o.probes.face_size,
                                    o.probes.projection == probe_projection::plain ? "plain"
                                    : o.probes.projection == probe_projection::box ? "box-projected"
                                                                                   : "sphere-projected"));
    }
    if (o.lookup.filter != lookup_filter::bilinear) {
        std::string bias = o.lookup.lod_bias == 0 ? "" : fmt::format(", LOD bias {:.2f}", o.lookup.lod_bias);
        std::string bias_id = o.lookup.lod_bias == 0 ? "" : fmt::format("-bias{:.2f}", o.lookup.lod_bias);
        if (o.lookup.filter == lookup_filter::trilinear) {
            id.push_back("trilinear" + bias_id);
            label.push_back("trilinear lookups" + bias);
        } else {
            id.push_back(fmt::format("anisotropic{}{}", o.lookup.max_anisotropy, bias_id));
            label.push_back(fmt::format("anisotropic lookups (up to {}x{})", o.lookup.max_anisotropy, bias));
        }
    }
    if (o.style == shading_style::toon) id = {"toon"}, label = {"toon shading"};
    variant_spec spec;
    spec.group = group;
    spec.settings = v;
    for (size_t i = 0; i < id.size(); ++i) {
        spec.id += (i ? "." : "") + id[i];
        spec.label += (i ? ", " : "") + label[i];
    }
    if (spec.id.empty()) spec.id = "environment", spec.label = "the environment alone";
    return spec;
}

void apply_group(variant_settings& into, const variant_settings& from, const std::string& group) {
    if (group == "irradiance") {
        into.approx.irradiance = from.approx.irradiance;
        into.approx.probes.diffuse = from.approx.probes.diffuse;
        into.approx.window = from.approx.window;
        into.map_width = from.map_width;
        into.map_height = from.map_height;
    } else if (group == "ao") {
        into.approx.ao = from.approx.ao;
        into.approx.ao_rays = from.approx.ao_rays;
        into.approx.ao_multibounce = from.approx.ao_multibounce;
    } else if (group == "fresnel") {
        into.approx.fresnel = from.approx.fresnel;
        into.approx.fresnel_power = from.approx.fresnel_power;
        into.fitted_fresnel = from.fitted_fresnel;
    } else if (group == "eval") {
        into.approx.eval = from.approx.eval;
    } else if (group == "eta") {
        into.one_eta = from.one_eta;
    } else if (group == "lights") {
        into.approx.traced_lights = from.approx.traced_lights;
    } else if (group == "lookup") {
        into.approx.lookup = from.approx.lookup;
    } else if (group == "secondary") {
        into.approx.secondary = from.approx.secondary;
        into.approx.probes.projection = from.approx.probes.projection;
    } else if (group == "glossy") {
        into.glossy_width = from.glossy_width;
        into.glossy_height = from.glossy_height;
    }
}

std::vector<variant_spec> study_variants(const scene& s, const std::vector<material_coverage>& seen,
                                         const std::optional<fresnel_fit_summary>& fit,
                                         std::vector<std::string>& skipped) {
    seen_kinds k = kinds_of(s, seen);
    variant_settings base;
    base.approx.ao_rays = 64;
    base.approx.spp = 4;  // the ground truth's first four camera rays per pixel
    std::vector<variant_spec> out{describe_variant(s, seen, base, "baseline")};
    auto add = [&](const std::string& group, auto change) {
        variant_settings v = base;
        change(v);
        out.push_back(describe_variant(s, seen, v, group));
    };
    if (k.lambertian) {
        for (sh_window w : {sh_window::hann, sh_window::lanczos, sh_window::non_negative})
            add("irradiance", [&](variant_settings& v) { v.approx.window = w; });
        // SH9 of a probe the path tracer renders at each Lambertian mesh's centre (rung 1)
        add("irradiance", [](variant_settings& v) { v.approx.probes.diffuse = true; });
        for (int w : {16, 32, 64})
            add("irradiance", [&](variant_settings& v) {
                v.approx.irradiance = irradiance_source::map;
                v.map_width = w;
                v.map_height = w / 2;
            });
        // exact E sums every texel of the map at every shaded sample
        double work = double(s.env.texel_count()) * s.film.width * s.film.height * base.approx.spp;
        if (work < 5e8)
            add("irradiance", [&](variant_settings& v) { v.approx.irradiance = irradiance_source::exact; });
        else
            skipped.push_back(fmt::format(
                "exact irradiance: {:.2g} texel sums per frame (the {}x{} map at every sample) is too slow "
                "to time; the decomposition takes the exact E from the direct render's irradiance layer",
                work, s.env.width, s.env.height));
        add("ao", [](variant_settings& v) { v.approx.ao = ao_source::none; });
        for (int rays : {16, 256}) add("ao", [&](variant_settings& v) { v.approx.ao_rays = rays; });
        add("ao", [](variant_settings& v) {
            v.approx.ao = ao_source::pixel;
            v.approx.ao_rays = 16;
        });
        add("ao", [](variant_settings& v) { v.approx.ao_multibounce = true; });
        // the map's dominant light and the scene's punctual lights with ray-traced shadows (rung 4)
        if (split_dominant_light(s.env).light.found || !s.lights.empty())
            add("lights", [](variant_settings& v) { v.approx.traced_lights = true; });
        else
            skipped.push_back(fmt::format(
                "traced lights: the map has no dominant light (its texels at a tenth of the brightest span "
                "more than {} sr) and the scene no punctual light",
                max_dominant_solid_angle));
    }
    if (k.glass) {
        add("fresnel", [](variant_settings& v) { v.approx.fresnel_power = 10; });
        if (fit) add("fresnel", [](variant_settings& v) { v.fitted_fresnel = true; });
        add("fresnel", [](variant_settings& v) { v.approx.fresnel = fresnel_model::exact; });
        if (k.dispersion) add("eta", [](variant_settings& v) { v.one_eta = true; });
    } else {
        skipped.push_back("refraction: the camera sees no glass");
    }
    if (k.mirror || k.glass || k.glossy) {
        add("eval", [](variant_settings& v) { v.approx.eval = evaluation::vertex; });
        // lookups filtered over each sample's share of the pixel (rung 0: a GPU's sampler)
        add("lookup", [](variant_settings& v) { v.approx.lookup.filter = lookup_filter::trilinear; });
        add("lookup", [](variant_settings& v) { v.approx.lookup.filter = lookup_filter::anisotropic; });
        add("lookup", [](variant_settings& v) {
            v.approx.lookup.filter = lookup_filter::anisotropic;
            v.approx.lookup.lod_bias = matched_lod_bias;
        });
        // rays traced beyond the environment at infinity (rungs 2 and 3)
        if (k.glass)
            add("secondary", [](variant_settings& v) { v.approx.secondary = secondary_rays::object; });
        add("secondary", [](variant_settings& v) { v.approx.secondary = secondary_rays::scene; });
        // local probes rendered by the path tracer (rung 1), the same renders for every projection
        for (probe_projection p : {probe_projection::plain, probe_projection::box, probe_projection::sphere})
            add("secondary", [&](variant_settings& v) { v.approx.probes.projection = p; });
    }
    if (k.glossy)
        for (int w : {32, 64})
            add("glossy", [&](variant_settings& v) {
                v.glossy_width = w;
                v.glossy_height = w / 2;
            });
    skipped.push_back("toon: no scene card asks for it (a card has no key for a shading style)");
    return out;
}

approx_options effective_options(const scene& s, const variant_settings& v,
                                 const std::optional<fresnel_fit_summary>& fit) {
    approx_options o = v.approx;
    auto glass = std::find_if(s.materials.begin(), s.materials.end(),
                              [](const material& m) { return m.type == material_type::dielectric; });
    if (glass == s.materials.end()) return o;
    if (v.one_eta) o.etas = vec3(1 / glass->ior);
    if (v.fitted_fresnel && fit) {
        o.fresnel_power = float(fit->power);
        // the fitted eta, the channels' dispersion kept about it
        vec3 etas = material_etas(*glass, o);
        o.etas = etas * float(fit->eta * fit->ior);
    }
    return o;
}

}  // namespace iblab
