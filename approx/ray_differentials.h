// Ray differentials (Igehy 1999, "Tracing ray differentials"): how the camera ray, the hit point,
// the shading normal and the reflected and refracted directions change from one pixel to the
// next, so that an environment lookup can be filtered over the pixel's footprint as a GPU's
// sampler does with the derivatives of its lookup vector.
#pragma once

#include "approx/env_filter.h"
#include "renderer/bvh.h"
#include "scene/camera.h"
#include "scene/scene.h"

namespace iblab {

/// The derivatives of the pinhole camera's unit ray direction through film point (x, y) with
/// respect to steps of `step` pixels in x and y (a supersampled frame steps 1 / sqrt(spp)).
direction_differential camera_ray_differential(const camera& c, const film& f, vec3 direction, float tan_half,
                                               float step);

/// How a ray changes as the film steps in x and in y: its origin (fixed for the pinhole camera;
/// a secondary ray starts where the primary one hit) and its direction.
struct ray_differential {
    vec3 dox, doy;
    direction_differential d;
};

/// Where the neighbouring rays meet the plane of the hit triangle: the derivatives of the hit
/// point, of the barycentrics (u, v of vertices 1 and 2) and of the unit interpolated shading
/// normal (zero on a mesh without normals), as the film steps in x and in y.
struct surface_differential {
    vec3 ns;  // the unit interpolated shading normal (the geometric one without normals)
    vec3 dpdx, dpdy;
    vec2 dbdx, dbdy;  // (du, dv)
    vec3 dndx, dndy;
};
surface_differential hit_differential(const scene& s, const hit& h, const ray& r, const ray_differential& d);

/// The derivatives of GLSL's reflect(i, n) = i - 2 (n.i) n from those of i and n.
direction_differential reflect_differential(vec3 i, vec3 n, const direction_differential& di,
                                            const direction_differential& dn);

/// The derivatives of GLSL's refract(i, n, eta) (unit i and n; zero under total internal
/// reflection, where the refracted vector is zero too).
direction_differential refract_differential(vec3 i, vec3 n, float eta, const direction_differential& di,
                                            const direction_differential& dn);

/// The derivatives of normalize(q0 (1 - u - v) + q1 u + q2 v): a vector interpolated across the
/// triangle from its vertices, as a vertex shader's output is.
direction_differential interpolated_differential(vec3 q0, vec3 q1, vec3 q2, vec2 b,
                                                 const surface_differential& sd);

}  // namespace iblab
