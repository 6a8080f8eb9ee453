#include "approx/ray_differentials.h"

#include <cmath>

namespace iblab {

namespace {

// d(normalize(q)) from dq: the change of q across its own direction, over its length.
vec3 normalized_change(vec3 q, vec3 dq) {
    float len = length(q);
    if (len == 0) return vec3(0);
    vec3 n = q / len;
    return (dq - n * dot(n, dq)) / len;
}

}  // namespace

direction_differential camera_ray_differential(const camera& c, const film& f, vec3 direction, float tan_half,
                                               float step) {
    // camera_direction is normalize(q), q = right sx + up sy + forward, with dsx/dx = 2 tan / H
    // and dsy/dy = -2 tan / H; |q| = 1 / (direction . forward)
    float per_pixel = 2 * tan_half / float(f.height) * step;
    vec3 q = direction / dot(direction, c.forward);
    return {normalized_change(q, c.right * per_pixel), normalized_change(q, c.up * -per_pixel)};
}

surface_differential hit_differential(const scene& s, const hit& h, const ray& r, const ray_differential& d) {
    const mesh& m = s.meshes[size_t(h.mesh)];
    const auto& tri = m.triangles[size_t(h.triangle)];
    vec3 p0 = m.positions[tri[0]], e1 = m.positions[tri[1]] - p0, e2 = m.positions[tri[2]] - p0;
    vec3 ng = cross(e1, e2);
    vec3 p = p0 + e1 * h.u + e2 * h.v;
    float t = dot(p - r.origin, r.direction), dn = dot(r.direction, ng);
    // the neighbouring ray (origin + dO) + (t + dt) (D + dD) stays on the triangle's plane
    auto point_change = [&](vec3 dO, vec3 dD) {
        if (dn == 0) return vec3(0);
        vec3 moved = dO + dD * t;
        float dt = -dot(moved, ng) / dn;
        return moved + r.direction * dt;
    };
    // dP = du e1 + dv e2, solved in the plane by least squares
    float a = dot(e1, e1), b = dot(e1, e2), c = dot(e2, e2), det = a * c - b * b;
    auto barycentric_change = [&](vec3 dp) {
        if (det == 0) return vec2{0, 0};
        float x = dot(e1, dp), y = dot(e2, dp);
        return vec2{(c * x - b * y) / det, (a * y - b * x) / det};
    };
    surface_differential out;
    out.ns = normalize(ng);
    out.dpdx = point_change(d.dox, d.d.dx);
    out.dpdy = point_change(d.doy, d.d.dy);
    out.dbdx = barycentric_change(out.dpdx);
    out.dbdy = barycentric_change(out.dpdy);
    if (!m.normals.empty()) {
        vec3 n0 = m.normals[tri[0]], n1 = m.normals[tri[1]], n2 = m.normals[tri[2]];
        direction_differential n = interpolated_differential(n0, n1, n2, {h.u, h.v}, out);
        vec3 q = n0 * (1 - h.u - h.v) + n1 * h.u + n2 * h.v;
        if (length(q) > 0) out.ns = normalize(q);
        out.dndx = n.dx;
        out.dndy = n.dy;
    }
    return out;
}

direction_differential reflect_differential(vec3 i, vec3 n, const direction_differential& di,
                                            const direction_differential& dn) {
    float ni = dot(n, i);
    auto change = [&](vec3 d_i, vec3 d_n) { return d_i - (n * (dot(d_n, i) + dot(n, d_i)) + d_n * ni) * 2; };
    return {change(di.dx, dn.dx), change(di.dy, dn.dy)};
}

direction_differential refract_differential(vec3 i, vec3 n, float eta, const direction_differential& di,
                                            const direction_differential& dn) {
    // t = eta i - mu n, mu = eta d + sqrt(k), d = n.i, k = 1 - eta^2 (1 - d^2)
    float d = dot(n, i), k = 1 - eta * eta * (1 - d * d);
    if (k <= 0) return {};
    float root = std::sqrt(k), mu = eta * d + root;
    auto change = [&](vec3 d_i, vec3 d_n) {
        float dd = dot(d_n, i) + dot(n, d_i);
        float dmu = (eta + eta * eta * d / root) * dd;
        return d_i * eta - n * dmu - d_n * mu;
    };
    return {change(di.dx, dn.dx), change(di.dy, dn.dy)};
}

direction_differential interpolated_differential(vec3 q0, vec3 q1, vec3 q2, vec2 b,
                                                 const surface_differential& sd) {
    vec3 q = q0 * (1 - b.x - b.y) + q1 * b.x + q2 * b.y;
    auto change = [&](vec2 db) { return normalized_change(q, (q1 - q0) * db.x + (q2 - q0) * db.y); };
    return {change(sd.dbdx), change(sd.dbdy)};
}

}  // namespace iblab
