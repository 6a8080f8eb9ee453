#include "study/study_decomposition.h"

#include <fmt/core.h>

#include <cmath>
#include <deque>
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

// An image of the chain as its two halves: the same image twice where it has no noise.
struct halves {
    const image* a;
    const image* b;
};

struct context {
    const scene& s;
    const bvh& accel;
    const study_reference& ref;
    const std::optional<fresnel_fit_summary>& fit;
    precompute_store& store;
    pixel_mask mask;
    std::map<std::string, image> aux;  // auxiliary renders by variant id
    std::deque<image> made;            // the chain's images made for one material

    const image& render(const std::vector<material_coverage>& seen, const variant_settings& v) {
        std::string id = describe_variant(s, seen, v, "").id;
        auto it = aux.find(id);
        if (it == aux.end()) it = aux.emplace(id, render_variant(s, accel, v, fit, store)).first;
        return it->second;
    }
    halves keep(image a, image b) {
        made.push_back(std::move(a));
        const image* first = &made.back();
        made.push_back(std::move(b));
        return {first, &made.back()};
    }
    // The mean over the mask and the channels of d / sqrt(R^2 + 0.01), d the halves' mean: the
    // signed counterpart of relMSE's d^2 / (R^2 + 0.01), additive along the chain.
    double signed_mean(const image& da, const image& db) const {
        double sum = 0;
        size_t n = 0;
        for (size_t p = 0; p < mask.size(); ++p) {
            if (!mask[p]) continue;
            for (size_t c = 0; c < 3; ++c) {
                size_t i = p * 3 + c;
                double r = ref.average.data[i];
                sum += 0.5 * (double(da.data[i]) + double(db.data[i])) / std::sqrt(r * r + 0.01);
                ++n;
            }
        }
        return n ? sum / double(n) : 0;
    }
    // One step of the chain: what removing one approximation changes, from `from` to `to`.
    decomposition_part step(const std::string& name, const std::string& description, halves from, halves to) {
        image da = difference(*from.a, *to.a), db = difference(*from.b, *to.b);
        floored_relmse value = relmse_of_difference(da, db, ref.average, mask);
        return {name, description, value.corrected, value.standard_error, signed_mean(da, db)};
    }
};

// Where the parts pull against each other: the largest part of each sign, when the smaller of
// the two is at least a fifth of the larger.
std::string cancellation(const decomposition_row& row) {
    const decomposition_part *up = nullptr, *down = nullptr;
    for (const decomposition_part& p : row.parts) {
        if (p.signed_mean > 0 && (!up || p.signed_mean > up->signed_mean)) up = &p;
        if (p.signed_mean < 0 && (!down || p.signed_mean < down->signed_mean)) down = &p;
    }
    if (!up || !down) return "";
    double small = std::min(up->signed_mean, -down->signed_mean),
           large = std::max(up->signed_mean, -down->signed_mean);
    if (small < 0.2 * large || large < 1e-3) return "";
    return fmt::format(
        "{} brightens ({:+.3g}) where {} darkens ({:+.3g}): they cancel in part, so the total's "
        "signed mean is {:+.3g}{}",
        up->name, up->signed_mean, down->name, down->signed_mean, row.signed_total,
        row.unexplained < 0 ? ", and the parts' relMSEs add up to more than the total's (the cross "
                              "terms are negative)"
                            : "");
}

}  // namespace

std::vector<decomposition_row> decompose(const scene& s, const bvh& accel, const study_reference& ref,
                                         const std::vector<material_coverage>& seen,
                                         const std::vector<variant_result>& variants,
                                         const std::optional<fresnel_fit_summary>& fit,
                                         precompute_store& store) {
    std::vector<decomposition_row> rows;
    context ctx{s, accel, ref, fit, store, {}, {}, {}};
    const float inv_pi_f = float(inv_pi);
    for (const material_coverage& m : seen) {
        ctx.mask = material_mask(ref.material_id, m.index);
        ctx.made.clear();
        const variant_result* best = nullptr;
        for (const variant_result& v : variants)
            if (v.spec.settings.approx.eval == evaluation::pixel && v.per_material.count(m.name) &&
                (!best ||
                 v.per_material.at(m.name).relmse_corrected < best->per_material.at(m.name).relmse_corrected))
                best = &v;
        if (!best) continue;
        decomposition_row row;
        row.material = m.name;
        row.type = to_string(m.type);
        row.variant = best->spec.id;
        row.total = best->per_material.at(m.name).relmse_corrected;
        // the chain from the variant to the reference, one approximation removed at each step
        halves at{&best->beauty, &best->beauty};
        auto step_to = [&](const std::string& name, halves to, const std::string& description) {
            row.parts.push_back(ctx.step(name, description, at, to));
            at = to;
        };
        const halves direct{&ref.direct_a.beauty, &ref.direct_b.beauty}, path{&ref.half_a, &ref.half_b};
        const variant_settings& b = best->spec.settings;
        switch (m.type) {
            case material_type::lambertian: {
                variant_settings no_ao = b;
                no_ao.approx.ao = ao_source::none;
                no_ao.approx.ao_multibounce = false;
                const image& unoccluded = ctx.render(seen, no_ao);
                std::string what = b.approx.ao == ao_source::vertex  ? "per-vertex AO"
                                   : b.approx.ao == ao_source::pixel ? "AO estimate per pixel"
                                                                     : "AO left out";
                if (b.approx.ao_multibounce) what += " with GTAO's multi-bounce";
                step_to(
                    what,
                    ctx.keep(product(unoccluded, ref.direct_a.ao), product(unoccluded, ref.direct_b.ao)),
                    "the variant's AO against the exact AO (the direct render's layer), times the variant's "
                    "albedo / pi x E");
                auto exact_e = [&](const direct_half& d) {
                    return product(product(d.albedo, d.ao, inv_pi_f), d.irradiance);
                };
                step_to("irradiance approximation", ctx.keep(exact_e(ref.direct_a), exact_e(ref.direct_b)),
                        fmt::format(
                            "E from {} against the exact E (the direct render's layer), times albedo / pi "
                            "x AO",
                            b.approx.irradiance == irradiance_source::sh9   ? "9-term SH"
                            : b.approx.irradiance == irradiance_source::map ? "the irradiance map"
                                                                            : "the exact sum"));
                auto visible = [&](const direct_half& d) {
                    return product(d.albedo, d.visible_irradiance, inv_pi_f);
                };
                step_to("visibility separation", ctx.keep(visible(ref.direct_a), visible(ref.direct_b)),
                        "albedo / pi x AO x E against albedo / pi x the visible irradiance (integral of V L "
                        "cos)");
                step_to("punctual lights", direct,
                        "the direct render's light beyond the map's (its punctual lights; none: noise only)");
                break;
            }
            case material_type::mirror:
            case material_type::glossy:
                step_to(
                    "reflection mapping", direct,
                    m.type == material_type::mirror
                        ? "the environment at infinity against the direct reference: self-reflection, "
                          "parallax"
                        : "the prefiltered map against the direct reference: self-reflection, parallax, the "
                          "split-sum lobe");
                break;
            case material_type::dielectric: {
                variant_settings current = b;
                if (b.one_eta) {
                    current.one_eta = false;
                    const image& three = ctx.render(seen, current);
                    step_to("one eta", {&three, &three}, "one eta against three (dispersion)");
                }
                variant_settings exact = current;
                exact.approx.fresnel = fresnel_model::exact;
                exact.fitted_fresnel = false;
                const image& exact_image = ctx.render(seen, exact);
                step_to("Schlick against exact Fresnel", {&exact_image, &exact_image},
                        "the same refraction vectors, Schlick's F against the exact F");
                step_to(
                    "one refraction", direct,
                    "one refraction at the front face, exact Fresnel, against the true two-interface path "
                    "(the direct reference)");
                break;
            }
        }
        step_to("interreflection", path, "path - direct: the light after more than one bounce");
        image va = difference(best->beauty, ref.half_a), vb = difference(best->beauty, ref.half_b);
        row.signed_total = ctx.signed_mean(va, vb);
        double sum = 0;
        for (const decomposition_part& p : row.parts) sum += p.value;
        row.unexplained = row.total - sum;
        row.cancellation = cancellation(row);
        rows.push_back(std::move(row));
    }
    return rows;
}

}  // namespace iblab
