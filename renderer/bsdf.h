// The BSDFs of section 4: Lambertian, perfect mirror, smooth dielectric (exact Fresnel), and
// one GGX microfacet lobe for glossy metal. Every sampler has its pdf beside it.
//
// Shading normals follow pbrt and Cycles: the BSDF is evaluated in the shading frame, but
// whether (wo, wi) is a reflection or a transmission is decided by the geometric normal. The
// Lambertian lobe is the cosine about the shading normal on wo's side of the triangle, as in
// Cycles (pbrt would also ask wo to be above the shading normal, darkening silhouettes).
#pragma once

#include <optional>

#include "scene/material.h"

namespace iblab {

/// What the BSDF needs to know about a hit point. For the reflection-only materials the
/// normals face wo; for a dielectric they keep the mesh's outward orientation.
struct surface {
    vec3 p;
    vec3 ng;  // unit geometric normal, on the same side as ns
    vec3 ns;  // unit shading normal
    material_type type = material_type::lambertian;
    vec3 base_color{0.8f};
    float ior = 1.5f;  // at the path's wavelength for a dispersive dielectric
    float alpha = 0;
};

struct bsdf_sample {
    vec3 wi;
    vec3 weight;  // f |cos| / pdf (for delta lobes: the reflectance or transmittance)
    float pdf;    // solid angle; 0 for a delta lobe
    bool delta;
    // The part of weight that is radiance's compression across a refraction, (n1 / n2)^2 (1 for
    // any other lobe): a path through a closed object undoes it on the way out.
    float compression = 1;
};

/// f(wo, wi) |ns . wi|; zero for delta lobes.
vec3 bsdf_eval(const surface& s, vec3 wo, vec3 wi);
/// Solid-angle pdf of bsdf_sample_direction producing wi; zero for delta lobes.
float bsdf_pdf(const surface& s, vec3 wo, vec3 wi);
/// Draws wi; u picks the direction, u_lobe the dielectric's reflect-or-refract choice.
std::optional<bsdf_sample> bsdf_sample_direction(const surface& s, vec3 wo, vec2 u, float u_lobe);

/// The normal a dielectric's Fresnel and refraction use at wo: the shading normal turned to wo's
/// side of the triangle, or the geometric one where that shading normal faces away from wo.
/// Its dot with wo is the incident cosine; eta is 1 / ior entering (wo on ng's side), else ior.
vec3 dielectric_normal(const surface& s, vec3 wo);
/// The exact Fresnel reflectance of a smooth dielectric seen from wo, at dielectric_normal: the
/// probability with which bsdf_sample_direction reflects (1 under total internal reflection).
float dielectric_reflectance(const surface& s, vec3 wo);

// GGX (Trowbridge-Reitz) pieces in the local frame (z = normal), exposed for tests and approx.
float ggx_d(vec3 h, float alpha);
float ggx_lambda(vec3 w, float alpha);
/// Visible-normal sampling (Heitz 2018, "Sampling the GGX Distribution of Visible Normals").
vec3 ggx_sample_visible_normal(vec3 wo, float alpha, vec2 u);

}  // namespace iblab
