#include "scene/envmap.h"

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <numbers>

#include "core/error.h"
#include "core/image.h"

namespace iblab {

namespace {

// Cube faces in file order, with their place in a horizontal cross (column, row).
constexpr std::array<const char*, 6> face_suffixes = {"_px", "_nx", "_py", "_ny", "_pz", "_nz"};
constexpr std::array<std::array<int, 2>, 6> cross_cells = {{{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}}};

// Copies an image's RGB into texels; NaN/Inf is an error, negative values are clamped.
void append_texels(const image& img, const std::string& file, int x0, int y0, int w, int h, envmap& env) {
    for (int y = y0; y < y0 + h; ++y)
        for (int x = x0; x < x0 + w; ++x) {
            vec3 texel;
            bool clamped = false;
            for (int c = 0; c < 3; ++c) {
                float value = img.at(x, y, std::min(c, img.channels == 2 ? 0 : img.channels - 1));
                if (!std::isfinite(value))
                    throw error(file, fmt::format("texel ({}, {}) channel {} is {}", x, y, "RGB"[c],
                                                  std::isnan(value) ? "NaN" : "Inf"));
                clamped |= value < 0;
                texel[c] = std::max(value, 0.0f);
            }
            env.clamped_texels += clamped;
            env.texels.push_back(texel);
        }
}

env_layout layout_from_aspect(const std::string& file, int w, int h) {
    if (w == 2 * h) return env_layout::latlong;
    if (w == h) return env_layout::angular;
    if (3 * w == 4 * h) return env_layout::cube;
    throw error(file, fmt::format("cannot tell the layout of a {}x{} map (2:1 lat-long, 4:3 cube "
                                  "cross, 1:1 angular); give the format",
                                  w, h));
}

int to_cell(float coordinate01, int n) {
    return std::clamp(int(coordinate01 * float(n)), 0, n - 1);
}

// Area of a face-plane rectangle [0, x] x [0, y] projected onto the sphere (signed).
double cube_area(double x, double y) {
    return std::atan2(x * y, std::sqrt(x * x + y * y + 1));
}

// d(solid angle)/d(area in the angular map's (a, b) plane) at a unit direction d, at polar
// angle theta from +Z: pi^2 sin(theta) / theta. sin(theta) is d's distance from the z axis and
// theta its atan2 with d.z: acos(d.z) gives float pi (a hair above pi, with a negative sine)
// for every d within 3e-4 rad of -Z. The floor keeps the density at -Z itself above zero.
float angular_density(vec3 d) {
    float r = std::sqrt(d.x * d.x + d.y * d.y), theta = std::atan2(r, d.z);
    return theta > 1e-6f ? pi * pi * std::max(r, 1e-7f) / theta : pi * pi;
}

// Point u of a texel's square as a direction (empty outside an angular map's disk). In double:
// a float column or row index, or a float cos(theta) near a pole, leaves too few bits for where
// in the texel the point is.
std::optional<vec3> point_direction(const envmap& env, int texel, vec2 u) {
    constexpr double pi_d = std::numbers::pi;
    int w = env.width, h = env.height;
    int i = texel % w, j = (texel / w) % h;
    double col = i + double(u.x), row = j + double(u.y);
    switch (env.layout) {
        case env_layout::latlong: {
            // Uniform in phi and in cos(theta) within the texel: uniform in solid angle.
            double phi = 2 * pi_d * (col / w - 0.5);
            double cos0 = std::cos(pi_d * j / h), cos1 = std::cos(pi_d * (j + 1) / h);
            double cos_theta = std::clamp(cos0 + (cos1 - cos0) * double(u.y), -1.0, 1.0);
            double sin_theta = std::sqrt(std::max(0.0, 1 - cos_theta * cos_theta));
            return vec3{float(sin_theta * std::cos(phi)), float(cos_theta), float(sin_theta * std::sin(phi))};
        }
        case env_layout::cube:
            return normalize(cube_direction(texel / (w * h), float(2 * col / w - 1), float(2 * row / h - 1)));
        case env_layout::angular: {
            double a = 2 * col / w - 1, b = 1 - 2 * row / h;
            double rho = std::sqrt(a * a + b * b);
            if (rho > 1) return std::nullopt;
            if (rho == 0) return vec3{0, 0, 1};
            double theta = pi_d * rho, s = std::sin(theta) / rho;
            return vec3{float(a * s), float(b * s), float(std::cos(theta))};
        }
    }
    return std::nullopt;
}

}  // namespace

cube_coords cube_face(vec3 d) {
    float ax = std::abs(d.x), ay = std::abs(d.y), az = std::abs(d.z);
    if (ax >= ay && ax >= az)
        return d.x >= 0 ? cube_coords{0, -d.z / ax, -d.y / ax} : cube_coords{1, d.z / ax, -d.y / ax};
    if (ay >= az) return d.y >= 0 ? cube_coords{2, d.x / ay, d.z / ay} : cube_coords{3, d.x / ay, -d.z / ay};
    return d.z >= 0 ? cube_coords{4, d.x / az, -d.y / az} : cube_coords{5, -d.x / az, -d.y / az};
}

vec3 cube_direction(int face, float sc, float tc) {
    switch (face) {
        case 0: return {1, -tc, -sc};
        case 1: return {-1, -tc, sc};
        case 2: return {sc, 1, tc};
        case 3: return {sc, -1, -tc};
        case 4: return {sc, -tc, 1};
        default: return {-sc, -tc, -1};
    }
}

envmap load_envmap(const std::string& path, const std::string& format, float intensity, float rotation_deg) {
    if (format != "auto" && format != "latlong" && format != "cube" && format != "angular")
        throw error(path, "unknown environment format '" + format + "' (auto, latlong, cube, angular)");
    envmap env;
    env.file = path;
    env.rotation_deg = rotation_deg;
    size_t px = path.rfind("_px");
    bool six_files = px != std::string::npos && (format == "auto" || format == "cube");
    if (six_files) {
        env.layout = env_layout::cube;
        for (int face = 0; face < 6; ++face) {
            std::string file = path;
            file.replace(px, 3, face_suffixes[size_t(face)]);
            image img = read_image(file);
            if (img.width != img.height) throw error(file, "a cube face must be square");
            if (face == 0) {
                env.width = env.height = img.width;
                env.texels.reserve(6 * size_t(img.width) * size_t(img.width));
            }
            if (img.width != env.width) throw error(file, "cube faces differ in size");
            append_texels(img, file, 0, 0, img.width, img.height, env);
        }
    } else {
        image img = read_image(path);
        env.layout = format == "auto"      ? layout_from_aspect(path, img.width, img.height)
                     : format == "latlong" ? env_layout::latlong
                     : format == "cube"    ? env_layout::cube
                                           : env_layout::angular;
        if (env.layout == env_layout::latlong && img.width != 2 * img.height)
            throw error(path, fmt::format("a {}x{} image is not a lat-long map, which is 2:1", img.width,
                                          img.height));
        if (env.layout == env_layout::cube) {
            if (3 * img.width != 4 * img.height || img.width % 4 != 0)
                throw error(path, "a cube map must be a 4:3 horizontal cross or six _px.. files");
            int n = img.width / 4;
            env.width = env.height = n;
            env.texels.reserve(6 * size_t(n) * size_t(n));
            for (auto [col, row] : cross_cells) append_texels(img, path, col * n, row * n, n, n, env);
        } else {
            if (env.layout == env_layout::angular && img.width != img.height)
                throw error(path, "an angular map must be square");
            env.width = img.width;
            env.height = img.height;
            env.texels.reserve(size_t(img.width) * size_t(img.height));
            append_texels(img, path, 0, 0, img.width, img.height, env);
        }
    }
    // the least that still describes a sphere of directions
    const int least = env.layout == env_layout::latlong ? 2 : env.layout == env_layout::cube ? 2 : 4;
    if (env.height < least)
        throw error(path, fmt::format("a {}x{} {} map is too small to be an environment map (at least {})",
                                      env.width, env.height, to_string(env.layout),
                                      env.layout == env_layout::latlong ? "4x2"
                                      : env.layout == env_layout::cube  ? "2x2 per face"
                                                                        : "4x4"));
    for (vec3& texel : env.texels) texel *= intensity;
    if (env.clamped_texels > 0)
        warn(fmt::format("{}: {} texels with negative values clamped to zero", path, env.clamped_texels));
    if (env.texels.size() > max_env_texels)
        throw error(path, fmt::format("{} texels is more than the {} that environment sampling supports; "
                                      "downsample the map",
                                      env.texels.size(), max_env_texels));
    return env;
}

image envmap_image(const envmap& env) {
    int n = env.width;
    bool cube = env.layout == env_layout::cube;
    image out(cube ? 4 * n : env.width, cube ? 3 * n : env.height, 3);
    for (int texel = 0; texel < env.texel_count(); ++texel) {
        int x = texel % env.width, y = (texel / env.width) % env.height;
        if (cube) {
            auto [col, row] = cross_cells[size_t(texel / (n * n))];
            x += col * n;
            y += row * n;
        }
        for (int c = 0; c < 3; ++c) out.at(x, y, c) = env.texels[size_t(texel)][c];
    }
    return out;
}

envmap constant_envmap(vec3 radiance, int width, int height) {
    envmap env;
    env.width = width;
    env.height = height;
    env.texels.assign(size_t(width) * height, radiance);
    env.file = "constant";
    return env;
}

vec3 map_from_world(const envmap& env, vec3 d) {
    if (env.rotation_deg == 0) return d;
    float a = -env.rotation_deg * pi / 180, c = std::cos(a), s = std::sin(a);
    return {c * d.x + s * d.z, d.y, -s * d.x + c * d.z};
}

vec3 world_from_map(const envmap& env, vec3 d) {
    if (env.rotation_deg == 0) return d;
    float a = env.rotation_deg * pi / 180, c = std::cos(a), s = std::sin(a);
    return {c * d.x + s * d.z, d.y, -s * d.x + c * d.z};
}

int texel_index(const envmap& env, vec3 d) {
    int w = env.width, h = env.height;
    switch (env.layout) {
        case env_layout::latlong: {
            float u = 0.5f + fast_atan2(d.z, d.x) / (2 * pi);
            float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / pi;
            return to_cell(v, h) * w + to_cell(u, w);
        }
        case env_layout::cube: {
            cube_coords c = cube_face(d);
            return c.face * w * h + to_cell((c.tc + 1) / 2, h) * w + to_cell((c.sc + 1) / 2, w);
        }
        case env_layout::angular: {
            float rho = std::acos(std::clamp(d.z, -1.0f, 1.0f)) / pi;
            float r = std::sqrt(d.x * d.x + d.y * d.y);
            float a = r > 0 ? d.x / r * rho : rho, b = r > 0 ? d.y / r * rho : 0;
            return to_cell((1 - b) / 2, h) * w + to_cell((a + 1) / 2, w);
        }
    }
    return 0;
}

double texel_solid_angle(const envmap& env, int texel) {
    constexpr double pi_d = std::numbers::pi;
    int w = env.width, h = env.height;
    int col = texel % w, row = (texel / w) % h;
    switch (env.layout) {
        case env_layout::latlong:
            return (2 * pi_d / w) * (std::cos(pi_d * row / h) - std::cos(pi_d * (row + 1) / h));
        case env_layout::cube: {
            double x0 = 2.0 * col / w - 1, x1 = 2.0 * (col + 1) / w - 1;
            double y0 = 2.0 * row / h - 1, y1 = 2.0 * (row + 1) / h - 1;
            return cube_area(x1, y1) - cube_area(x0, y1) - cube_area(x1, y0) + cube_area(x0, y0);
        }
        case env_layout::angular: {
            // No closed form for a square texel: integrate d(omega)/d(a, b) = pi sin(pi rho) / rho
            // numerically. Inside the disk it is smooth (4 x 4 Gauss-Legendre is exact to ~1e-9);
            // a texel the rim cuts gets a 32 x 32 midpoint rule over the part in the disk.
            double a0 = 2.0 * col / w - 1, b0 = 1 - 2.0 * (row + 1) / h, da = 2.0 / w, db = 2.0 / h;
            auto density = [](double a, double b) {
                double rho = std::sqrt(a * a + b * b);
                return rho > 0 ? pi_d * std::sin(pi_d * rho) / rho : pi_d * pi_d;
            };
            bool inside = true;
            for (double a : {a0, a0 + da})
                for (double b : {b0, b0 + db}) inside = inside && a * a + b * b <= 1;
            double sum = 0;
            if (inside) {
                constexpr double x[4] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563,
                                         0.8611363115940526};
                constexpr double wt[4] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461,
                                          0.3478548451374538};
                for (int j = 0; j < 4; ++j)
                    for (int i = 0; i < 4; ++i)
                        sum +=
                            wt[i] * wt[j] * density(a0 + da * (x[i] + 1) / 2, b0 + db * (x[j] + 1) / 2) / 4;
                return sum * da * db;
            }
            constexpr int n = 32;
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    double a = a0 + da * (i + 0.5) / n, b = b0 + db * (j + 0.5) / n;
                    if (a * a + b * b <= 1) sum += density(a, b);
                }
            return sum * da * db / (n * n);
        }
    }
    return 0;
}

std::optional<vec3> texel_point_direction(const envmap& env, int texel, vec2 u) {
    // A float direction within round-off of the texel's edge (about 1e-7 of the circle, far
    // more near the lat-long poles, where acos magnifies it) may look up the neighbour: a
    // sample would then carry this texel's radiance and pdf in a direction whose lookup gives
    // another's. Pull such a point towards the texel's centre until it maps back; that moves
    // only points a hair from the edge, by a hair.
    std::optional<vec3> d = point_direction(env, texel, u);
    for (int attempt = 0; d && texel_index(env, *d) != texel && attempt <= 16; ++attempt) {
        float pull = std::ldexp(1.0f, attempt - 16);  // 2^-16 of the way, doubling, up to all of it
        u = {u.x + (0.5f - u.x) * pull, u.y + (0.5f - u.y) * pull};
        d = point_direction(env, texel, u);
    }
    return d;
}

float texel_jacobian(const envmap& env, int texel, vec3 d) {
    int w = env.width, h = env.height;
    switch (env.layout) {
        case env_layout::latlong: return float(texel_solid_angle(env, texel));
        case env_layout::cube: {
            cube_coords c = cube_face(d);
            float r2 = 1 + c.sc * c.sc + c.tc * c.tc;
            return 4.0f / float(w * h) / (r2 * std::sqrt(r2));
        }
        case env_layout::angular: return 4.0f / float(w * h) * angular_density(d);
    }
    return 0;
}

}  // namespace iblab
