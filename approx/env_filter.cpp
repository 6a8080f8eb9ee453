#include "approx/env_filter.h"

#include <algorithm>
#include <cmath>

namespace iblab {

namespace {

// The four texels around a continuous texel coordinate (x, y) and their bilinear weights.
struct taps {
    int x0, y0;
    float fx, fy;
};

taps bilinear_taps(float x, float y) {
    float fx0 = std::floor(x), fy0 = std::floor(y);
    return {int(fx0), int(fy0), x - fx0, y - fy0};
}

vec3 blend(vec3 a, vec3 b, vec3 c, vec3 d, float fx, float fy) {
    return lerp(lerp(a, b, fx), lerp(c, d, fx), fy);
}

}  // namespace

vec3 latlong_texel_centre(const envmap& env, int texel) {
    int i = texel % env.width, j = texel / env.width;
    double theta = double(pi) * (j + 0.5) / env.height, phi = 2 * double(pi) * ((i + 0.5) / env.width - 0.5);
    vec3 d{float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
           float(std::sin(theta) * std::sin(phi))};
    return world_from_map(env, d);
}

namespace {

// Where a map-frame direction falls on a layout's image: the face (0 but for a cube map) and
// continuous coordinates across it, (0, 0) the top-left corner, (1, 1) the bottom-right.
struct map_point {
    int face = 0;
    float s = 0, t = 0;
};

map_point map_point_of(const envmap& env, vec3 d) {
    switch (env.layout) {
        case env_layout::latlong:
            return {0, 0.5f + fast_atan2(d.z, d.x) / (2 * pi), std::acos(std::clamp(d.y, -1.0f, 1.0f)) / pi};
        case env_layout::cube: {
            cube_coords c = cube_face(d);
            return {c.face, (c.sc + 1) / 2, (c.tc + 1) / 2};
        }
        case env_layout::angular: {
            float rho = std::acos(std::clamp(d.z, -1.0f, 1.0f)) / pi, r = std::sqrt(d.x * d.x + d.y * d.y);
            float a = r > 0 ? d.x / r * rho : rho, b = r > 0 ? d.y / r * rho : 0;
            return {0, (a + 1) / 2, (1 - b) / 2};
        }
    }
    return {};
}

// The bilinear lookup of one map (any level of a mip chain) at a point of its image.
vec3 bilinear_at(const envmap& env, map_point p) {
    int w = env.width, h = env.height;
    auto texel = [&](int index) { return env.texels[size_t(index)]; };
    taps t = bilinear_taps(p.s * float(w) - 0.5f, p.t * float(h) - 0.5f);
    auto blend_taps = [&](auto at) {
        return blend(at(t.x0, t.y0), at(t.x0 + 1, t.y0), at(t.x0, t.y0 + 1), at(t.x0 + 1, t.y0 + 1), t.fx,
                     t.fy);
    };
    switch (env.layout) {
        case env_layout::latlong:
            return blend_taps(
                [&](int x, int y) { return texel(std::clamp(y, 0, h - 1) * w + ((x % w) + w) % w); });
        case env_layout::cube:
            // A tap beyond the face's edge is the texel of the neighbouring face in that
            // direction: the face plane extended, looked up again (seamless cube filtering).
            return blend_taps([&](int x, int y) {
                if (x >= 0 && x < w && y >= 0 && y < h) return texel(p.face * w * h + y * w + x);
                vec3 beyond = cube_direction(p.face, 2 * (float(x) + 0.5f) / float(w) - 1,
                                             2 * (float(y) + 0.5f) / float(h) - 1);
                return texel(texel_index(env, beyond));
            });
        case env_layout::angular:
            return blend_taps(
                [&](int x, int y) { return texel(std::clamp(y, 0, h - 1) * w + std::clamp(x, 0, w - 1)); });
    }
    return vec3(0);
}

// d(s, t) / d(direction) applied to a change dd of a unit map-frame direction d: analytic for the
// lat-long and cube layouts, by central differences for the angular one (singular only at its
// rim, the direction straight behind).
vec2 map_point_derivative(const envmap& env, vec3 d, vec3 dd) {
    switch (env.layout) {
        case env_layout::latlong: {
            // s = 1/2 + atan2(z, x) / (2 pi), t = acos(y) / pi
            float rho2 = std::max(d.x * d.x + d.z * d.z, 1e-12f);
            return {(d.x * dd.z - d.z * dd.x) / rho2 / (2 * pi), -dd.y / (pi * std::sqrt(rho2))};
        }
        case env_layout::cube: {
            // s = (S.d / M.d + 1) / 2 with the face's major axis M and its s and t axes S and T
            map_point p = map_point_of(env, d);
            vec3 m = cube_direction(p.face, 0, 0), sa = cube_direction(p.face, 1, 0) - m,
                 ta = cube_direction(p.face, 0, 1) - m;
            float md = dot(m, d), sc = dot(sa, d) / md, tc = dot(ta, d) / md;
            return {(dot(sa, dd) - sc * dot(m, dd)) / md / 2, (dot(ta, dd) - tc * dot(m, dd)) / md / 2};
        }
        case env_layout::angular: {
            float len = length(dd);
            if (len == 0) return {0, 0};
            constexpr float h = 1e-3f;
            map_point a = map_point_of(env, normalize(d + dd * (h / len))),
                      b = map_point_of(env, normalize(d - dd * (h / len)));
            return {(a.s - b.s) * len / (2 * h), (a.t - b.t) * len / (2 * h)};
        }
    }
    return {0, 0};
}

}  // namespace

vec3 sample_bilinear(const envmap& env, vec3 world_dir) {
    return bilinear_at(env, map_point_of(env, map_from_world(env, world_dir)));
}

std::vector<envmap> coarser_mip_levels(const envmap& env) {
    std::vector<envmap> levels;
    const envmap* finer = &env;
    const int faces = env.layout == env_layout::cube ? 6 : 1;
    while (finer->width > 1 || finer->height > 1) {
        envmap next;
        next.layout = env.layout;
        next.rotation_deg = env.rotation_deg;
        next.file = env.file;
        next.width = std::max(1, finer->width / 2);
        next.height = std::max(1, finer->height / 2);
        next.texels.resize(size_t(faces * next.width * next.height));
        const int fw = finer->width, fh = finer->height;
        // a box over the 2 x 2 texels above (a column or a row alone where the finer side is 1)
        for (int f = 0; f < faces; ++f)
            for (int y = 0; y < next.height; ++y)
                for (int x = 0; x < next.width; ++x) {
                    vec3 sum;
                    int n = 0;
                    for (int yy = 2 * y; yy < std::min(2 * y + 2, fh); ++yy)
                        for (int xx = 2 * x; xx < std::min(2 * x + 2, fw); ++xx, ++n)
                            sum += finer->texels[size_t((f * fh + yy) * fw + xx)];
                    next.texels[size_t((f * next.height + y) * next.width + x)] = sum / float(n);
                }
        levels.push_back(std::move(next));
        finer = &levels.back();
    }
    return levels;
}

vec2 texel_footprint(const envmap& env, vec3 world_dir, vec3 world_change) {
    vec2 st = map_point_derivative(env, map_from_world(env, world_dir), map_from_world(env, world_change));
    return {st.x * float(env.width), st.y * float(env.height)};
}

vec3 sample_filtered(const envmap& env, const std::vector<envmap>& coarser, vec3 world_dir,
                     const direction_differential& d, const lookup_settings& lookup, int* probes_taken) {
    if (probes_taken) *probes_taken = 1;
    if (lookup.filter == lookup_filter::bilinear) return sample_bilinear(env, world_dir);
    vec2 fx = texel_footprint(env, world_dir, d.dx), fy = texel_footprint(env, world_dir, d.dy);
    float lx = std::hypot(fx.x, fx.y), ly = std::hypot(fy.x, fy.y);
    float major = std::max(lx, ly), minor = std::min(lx, ly);
    // The EXT_texture_filter_anisotropic reading: N probes along the major axis, the level of
    // the footprint's length over N; trilinear is N = 1, the level of the major axis.
    int probes = 1;
    if (lookup.filter == lookup_filter::anisotropic && major > 0)
        // (a footprint square but for float rounding takes one probe)
        probes = minor > 0 ? std::clamp(int(std::ceil(major / minor * (1 - 1e-5f))), 1, lookup.max_anisotropy)
                           : lookup.max_anisotropy;
    if (probes_taken) *probes_taken = probes;
    const int levels = int(coarser.size()) + 1;
    float lod = major > 0
                    ? std::clamp(std::log2(major / float(probes)) + lookup.lod_bias, 0.0f, float(levels - 1))
                    : 0.0f;
    int l0 = int(lod);
    float f = lod - float(l0);
    auto level = [&](int l) -> const envmap& { return l == 0 ? env : coarser[size_t(l - 1)]; };
    vec3 axis = lx >= ly ? d.dx : d.dy;
    vec3 sum;
    for (int i = 0; i < probes; ++i) {
        vec3 dir = probes == 1 ? world_dir
                               : normalize(world_dir + axis * ((float(i) + 0.5f) / float(probes) - 0.5f));
        map_point p = map_point_of(env, map_from_world(env, dir));
        vec3 c = bilinear_at(level(l0), p);
        if (f > 0 && l0 + 1 < levels) c = lerp(c, bilinear_at(level(l0 + 1), p), f);
        sum += c;
    }
    return sum / float(probes);
}

}  // namespace iblab
