#include "renderer/bsdf.h"

#include "renderer/fresnel.h"
#include "renderer/sampling.h"

namespace iblab {

namespace {

bool same_side(vec3 a, vec3 b, vec3 n) {
    return dot(a, n) * dot(b, n) > 0;
}

// The Lambertian lobe is the cosine about the shading normal on wo's side of the surface, as
// Cycles has it: where the view is below the shading normal but above the triangle, light still
// comes from the shading normal's hemisphere, less what lies below the triangle.
vec3 lambert_normal(const surface& s, vec3 wo) {
    return dot(wo, s.ng) >= 0 ? s.ns : -s.ns;
}

// GGX reflection in the local frame: f cos_i, and the pdf of visible-normal sampling.
vec3 ggx_eval(vec3 base_color, float alpha, vec3 wo, vec3 wi) {
    if (wo.z <= 0 || wi.z <= 0) return vec3(0);
    vec3 h = normalize(wo + wi);
    float g2 = 1 / (1 + ggx_lambda(wo, alpha) + ggx_lambda(wi, alpha));  // height-correlated
    return base_color * (ggx_d(h, alpha) * g2 / (4 * wo.z));
}

float ggx_pdf(float alpha, vec3 wo, vec3 wi) {
    if (wo.z <= 0 || wi.z <= 0) return 0;
    vec3 h = normalize(wo + wi);
    float g1 = 1 / (1 + ggx_lambda(wo, alpha));
    return g1 * ggx_d(h, alpha) / (4 * wo.z);
}

}  // namespace

vec3 dielectric_normal(const surface& s, vec3 wo) {
    bool entering = dot(wo, s.ng) > 0;
    vec3 n = entering ? s.ns : -s.ns;
    if (dot(wo, n) <= 0) n = entering ? s.ng : -s.ng;  // shading normal faces away
    return n;
}

namespace {

// A smooth dielectric as wo sees it: the normal on wo's side (dielectric_normal), the relative
// IOR eta (1 / ior entering, else ior) and the Fresnel reflectance there.
struct dielectric_side {
    vec3 n;
    float eta;
    float reflectance;
};
dielectric_side dielectric_side_seen_from(const surface& s, vec3 wo) {
    float eta = dot(wo, s.ng) > 0 ? 1 / s.ior : s.ior;
    vec3 n = dielectric_normal(s, wo);
    return {n, eta, fresnel_dielectric(dot(wo, n), eta)};
}

}  // namespace

float dielectric_reflectance(const surface& s, vec3 wo) {
    return dielectric_side_seen_from(s, wo).reflectance;
}

float ggx_d(vec3 h, float alpha) {
    if (h.z <= 0) return 0;
    float a2 = alpha * alpha, c2 = h.z * h.z;
    float t = c2 * (a2 - 1) + 1;
    return a2 / (pi * t * t);
}

float ggx_lambda(vec3 w, float alpha) {
    float c2 = w.z * w.z;
    if (c2 <= 0) return 0;
    float tan2 = std::max(0.0f, 1 - c2) / c2;
    return (std::sqrt(1 + alpha * alpha * tan2) - 1) / 2;
}

vec3 ggx_sample_visible_normal(vec3 wo, float alpha, vec2 u) {
    vec3 vh = normalize(vec3{alpha * wo.x, alpha * wo.y, wo.z});
    float len2 = vh.x * vh.x + vh.y * vh.y;
    vec3 t1 = len2 > 0 ? vec3{-vh.y, vh.x, 0} / std::sqrt(len2) : vec3{1, 0, 0};
    vec3 t2 = cross(vh, t1);
    float r = std::sqrt(u.x), phi = 2 * pi * u.y;
    float p1 = r * std::cos(phi), p2 = r * std::sin(phi);
    float blend = 0.5f * (1 + vh.z);
    p2 = (1 - blend) * std::sqrt(std::max(0.0f, 1 - p1 * p1)) + blend * p2;
    vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1 - p1 * p1 - p2 * p2)) * vh;
    return normalize(vec3{alpha * nh.x, alpha * nh.y, std::max(0.0f, nh.z)});
}

vec3 bsdf_eval(const surface& s, vec3 wo, vec3 wi) {
    if (!same_side(wo, wi, s.ng)) return vec3(0);  // every non-delta lobe only reflects
    switch (s.type) {
        case material_type::lambertian: {
            float cos_i = dot(wi, lambert_normal(s, wo));
            return cos_i > 0 ? s.base_color * (inv_pi * cos_i) : vec3(0);
        }
        case material_type::glossy: {
            frame f = frame::from_normal(s.ns);
            return ggx_eval(s.base_color, s.alpha, f.to_local(wo), f.to_local(wi));
        }
        case material_type::mirror:
        case material_type::dielectric: return vec3(0);
    }
    return vec3(0);
}

float bsdf_pdf(const surface& s, vec3 wo, vec3 wi) {
    if (!same_side(wo, wi, s.ng)) return 0;
    switch (s.type) {
        case material_type::lambertian: {
            float cos_i = dot(wi, lambert_normal(s, wo));
            return cos_i > 0 ? cos_i * inv_pi : 0;
        }
        case material_type::glossy: {
            frame f = frame::from_normal(s.ns);
            return ggx_pdf(s.alpha, f.to_local(wo), f.to_local(wi));
        }
        case material_type::mirror:
        case material_type::dielectric: return 0;
    }
    return 0;
}

std::optional<bsdf_sample> bsdf_sample_direction(const surface& s, vec3 wo, vec2 u, float u_lobe) {
    switch (s.type) {
        case material_type::lambertian: {
            frame f = frame::from_normal(lambert_normal(s, wo));
            vec3 local = sample_cosine_hemisphere(u);
            vec3 wi = f.to_world(local);
            if (!same_side(wo, wi, s.ng) || local.z <= 0) return std::nullopt;
            return bsdf_sample{wi, s.base_color, local.z * inv_pi, false};
        }
        case material_type::glossy: {
            frame f = frame::from_normal(s.ns);
            vec3 wo_local = f.to_local(wo);
            if (wo_local.z <= 0) return std::nullopt;
            vec3 h = ggx_sample_visible_normal(wo_local, s.alpha, u);
            vec3 wi_local = reflect(wo_local, h);
            vec3 wi = f.to_world(wi_local);
            if (wi_local.z <= 0 || !same_side(wo, wi, s.ng)) return std::nullopt;
            float pdf = ggx_pdf(s.alpha, wo_local, wi_local);
            if (!(pdf > 0)) return std::nullopt;
            // f cos / pdf = base_color G2 / G1(wo)
            float lo = ggx_lambda(wo_local, s.alpha), li = ggx_lambda(wi_local, s.alpha);
            return bsdf_sample{wi, s.base_color * ((1 + lo) / (1 + lo + li)), pdf, false};
        }
        case material_type::mirror: {
            vec3 n = dot(wo, s.ns) >= 0 ? s.ns : -s.ns;
            vec3 wi = reflect(wo, n);
            if (!same_side(wo, wi, s.ng)) return std::nullopt;
            return bsdf_sample{wi, s.base_color, 0, true};
        }
        case material_type::dielectric: {
            auto [n, eta, reflectance] = dielectric_side_seen_from(s, wo);
            if (u_lobe < reflectance) {
                vec3 wi = reflect(wo, n);
                if (!same_side(wo, wi, s.ng)) return std::nullopt;
                return bsdf_sample{wi, vec3(1), 0, true};
            }
            std::optional<vec3> wi = refract(wo, n, eta);
            if (!wi || same_side(wo, *wi, s.ng)) return std::nullopt;
            // Radiance is compressed by (n1 / n2)^2 crossing into the denser medium.
            return bsdf_sample{normalize(*wi), s.base_color * (eta * eta), 0, true, eta * eta};
        }
    }
    return std::nullopt;
}

}  // namespace iblab
