#include "study/study_decomposition.h"

#include <fmt/core.h>

#include <map>

namespace iblab {

namespace {

// A product per pixel of an RGB image and a one-channel (or RGB) image, times a constant.
image product(const image& a, const image& b, float scale = 1) {
    image out = a;
    for (size_t p = 0; p < size_t(a.width) * size_t(a.height); ++p)
        for (size_t c = 0; c < 3; ++c)
            out.data[p * 3 + c] = a.data[p * 3 + c] * b.data[b.channels == 1 ? p : p * 3 + c] * scale;
    return out;
}

struct context {
    const scene& s;
    const bvh& accel;
    const study_reference& ref;
    const std::optional<fresnel_fit_summary>& fit;
    precompute_store& store;
    pixel_mask mask;
    std::map<std::string, image> aux;  // auxiliary renders by variant id

    const image& render(const std::vector<material_coverage>& seen, const variant_settings& v) {
        std::string id = describe_variant(s, seen, v, "").id;
        auto it = aux.find(id);
        if (it == aux.end()) it = aux.emplace(id, render_variant(s, accel, v, fit, store)).first;
        return it->second;
    }
    // relMSE of the noiseless `test` against the halves of a noisy `target`
    floored_relmse against(const image& test, const image& target_a, const image& target_b) {
        return relmse_of_difference(difference(test, target_a), difference(test, target_b), ref.average,
                                    mask);
    }
    floored_relmse between(const image& test, const image& target) {
        image d = difference(test, target);
        return relmse_of_difference(d, d, ref.average, mask);
    }
};

}  // namespace

std::vector<decomposition_row> decompose(const scene& s, const bvh& accel, const study_reference& ref,
                                         const std::vector<material_coverage>& seen,
                                         const std::vector<variant_result>& variants,
                                         const std::optional<fresnel_fit_summary>& fit,
                                         precompute_store& store) {
    std::vector<decomposition_row> rows;
    context ctx{s, accel, ref, fit, store, {}, {}};
    const float inv_pi_f = float(inv_pi);
    for (const material_coverage& m : seen) {
        ctx.mask.assign(ref.material_id.data.size(), 0);
        for (size_t p = 0; p < ctx.mask.size(); ++p) ctx.mask[p] = ref.material_id.data[p] == float(m.index);
        const variant_result* best = nullptr;
        for (const variant_result& v : variants)
            if (v.spec.settings.approx.eval == evaluation::pixel && v.per_material.count(m.name) &&
                (!best ||
                 v.per_material.at(m.name).relmse_corrected < best->per_material.at(m.name).relmse_corrected))
                best = &v;
        if (!best) continue;
        decomposition_row row{
            m.name, to_string(m.type), best->spec.id, best->per_material.at(m.name).relmse_corrected, 0, {}};
        auto part = [&](const std::string& name, const floored_relmse& value,
                        const std::string& description) {
            row.parts.push_back({name, description, value.corrected, value.standard_error});
        };
        // path - direct: the light that arrives after more than one bounce
        part("interreflection",
             relmse_of_difference(difference(ref.direct_a.beauty, ref.half_a),
                                  difference(ref.direct_b.beauty, ref.half_b), ref.average, ctx.mask),
             "path - direct: no approximation here models it");
        const variant_settings& b = best->spec.settings;
        switch (m.type) {
            case material_type::lambertian: {
                // AO x E against the visible irradiance, both from the direct render's layers
                auto separated = [&](const direct_half& d) {
                    return difference(product(product(d.albedo, d.ao, inv_pi_f), d.irradiance),
                                      product(d.albedo, d.visible_irradiance, inv_pi_f));
                };
                image da = separated(ref.direct_a), db = separated(ref.direct_b);
                part("visibility separation", relmse_of_difference(da, db, ref.average, ctx.mask),
                     "albedo / pi x AO x E against albedo / pi x the visible irradiance (integral of V L "
                     "cos)");
                variant_settings no_ao = b;
                no_ao.approx.ao = ao_source::none;
                no_ao.approx.ao_multibounce = false;
                const image& unoccluded = ctx.render(seen, no_ao);
                part("irradiance approximation",
                     ctx.against(unoccluded, product(ref.direct_a.albedo, ref.direct_a.irradiance, inv_pi_f),
                                 product(ref.direct_b.albedo, ref.direct_b.irradiance, inv_pi_f)),
                     fmt::format("albedo / pi x E from {} against the exact E (the direct render's layer)",
                                 b.approx.irradiance == irradiance_source::sh9   ? "9-term SH"
                                 : b.approx.irradiance == irradiance_source::map ? "the irradiance map"
                                                                                 : "the exact sum"));
                variant_settings plain_ao = b;
                plain_ao.approx.ao_multibounce = false;
                const image& shaded = ctx.render(seen, plain_ao);
                std::string what = b.approx.ao == ao_source::vertex  ? "per-vertex interpolation"
                                   : b.approx.ao == ao_source::pixel ? "AO estimate per pixel"
                                                                     : "AO left out";
                part(what,
                     ctx.against(shaded, product(unoccluded, ref.direct_a.ao),
                                 product(unoccluded, ref.direct_b.ao)),
                     "the variant's AO against the exact AO (the direct render's layer), times the same E");
                break;
            }
            case material_type::mirror:
            case material_type::glossy:
                part("reflection mapping",
                     ctx.against(best->beauty, ref.direct_a.beauty, ref.direct_b.beauty),
                     m.type == material_type::mirror
                         ? "the environment at infinity against the direct reference: self-reflection, "
                           "parallax"
                         : "the prefiltered map against the direct reference: self-reflection, parallax, the "
                           "split-sum lobe");
                break;
            case material_type::dielectric: {
                variant_settings exact = b;
                exact.approx.fresnel = fresnel_model::exact;
                exact.fitted_fresnel = false;
                const image& exact_image = ctx.render(seen, exact);
                part("Schlick against exact Fresnel", ctx.between(best->beauty, exact_image),
                     "the same refraction vectors, Schlick's F against the exact F");
                part("one refraction", ctx.against(exact_image, ref.direct_a.beauty, ref.direct_b.beauty),
                     "one refraction at the front face, exact Fresnel, against the true two-interface path "
                     "(the direct reference)");
                variant_settings three = b;
                three.one_eta = false;
                part("one eta",
                     b.one_eta ? ctx.between(best->beauty, ctx.render(seen, three)) : floored_relmse{},
                     b.one_eta ? "one eta against three (dispersion)" : "the variant draws three etas");
                break;
            }
        }
        double sum = 0;
        for (const decomposition_part& p : row.parts) sum += p.value;
        row.unexplained = row.total - sum;
        rows.push_back(std::move(row));
    }
    return rows;
}

}  // namespace iblab
