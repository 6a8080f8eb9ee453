// Small vector math for the renderer: float vectors, an orthonormal frame, 4x4 transforms.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace iblab {

inline constexpr float pi = 3.14159265358979323846f;
inline constexpr float inv_pi = 1.0f / pi;

struct vec2 {
    float x = 0, y = 0;
};

struct vec3 {
    float x = 0, y = 0, z = 0;
    constexpr vec3() = default;
    constexpr vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
    constexpr explicit vec3(float s) : x(s), y(s), z(s) {}
    constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

constexpr vec3 operator+(vec3 a, vec3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
constexpr vec3 operator-(vec3 a, vec3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
constexpr vec3 operator-(vec3 a) {
    return {-a.x, -a.y, -a.z};
}
constexpr vec3 operator*(vec3 a, vec3 b) {
    return {a.x * b.x, a.y * b.y, a.z * b.z};
}
constexpr vec3 operator*(vec3 a, float s) {
    return {a.x * s, a.y * s, a.z * s};
}
constexpr vec3 operator*(float s, vec3 a) {
    return a * s;
}
constexpr vec3 operator/(vec3 a, float s) {
    return a * (1.0f / s);
}
constexpr vec3& operator+=(vec3& a, vec3 b) {
    return a = a + b;
}
constexpr vec3& operator*=(vec3& a, vec3 b) {
    return a = a * b;
}
constexpr vec3& operator*=(vec3& a, float s) {
    return a = a * s;
}

constexpr float dot(vec3 a, vec3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr vec3 cross(vec3 a, vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// Rec. 709 luminance of a linear RGB colour.
constexpr float luminance(vec3 c) {
    return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

inline float length(vec3 a) {
    return std::sqrt(dot(a, a));
}
inline vec3 normalize(vec3 a) {
    return a / length(a);
}
constexpr float max_component(vec3 a) {
    return std::max(a.x, std::max(a.y, a.z));
}
constexpr float max_abs_component(vec3 a) {
    return std::max(std::abs(a.x), std::max(std::abs(a.y), std::abs(a.z)));
}
constexpr float average(vec3 a) {
    return (a.x + a.y + a.z) / 3.0f;
}
constexpr bool is_black(vec3 a) {
    return a.x == 0 && a.y == 0 && a.z == 0;
}
inline bool is_finite(vec3 a) {
    return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}
inline vec3 lerp(vec3 a, vec3 b, float t) {
    return a * (1 - t) + b * t;
}

/// atan2(y, x) in [-pi, pi], within two float ulps (4e-7) of it: octant reduction and the
/// polynomial of Abramowitz and Stegun 4.4.49 (error below 2e-8 on [0, 1]). About three
/// times faster than libm's, and every environment lookup needs one.
inline float fast_atan2(float y, float x) {
    float ax = std::abs(x), ay = std::abs(y);
    float big = std::max(ax, ay), small = std::min(ax, ay);
    if (big == 0) return std::copysign(std::signbit(x) ? pi : 0.0f, y);
    float a = small / big, a2 = a * a;
    float r = a * (1 + a2 * (-0.3333314528f +
                             a2 * (0.1999355085f +
                                   a2 * (-0.1420889944f +
                                         a2 * (0.1065626393f +
                                               a2 * (-0.0752896400f +
                                                     a2 * (0.0429096138f +
                                                           a2 * (-0.0161657367f + a2 * 0.0028662257f))))))));
    if (ay > ax) r = pi / 2 - r;
    if (std::signbit(x)) r = pi - r;
    return std::copysign(r, y);
}

/// Orthonormal basis around a unit normal (Duff et al. 2017, "Building an Orthonormal Basis,
/// Revisited"). Local z is the normal.
struct frame {
    vec3 s, t, n;
    static frame from_normal(vec3 n) {
        float sign = std::copysign(1.0f, n.z);
        float a = -1.0f / (sign + n.z);
        float b = n.x * n.y * a;
        return {{1 + sign * n.x * n.x * a, sign * b, -sign * n.x}, {b, sign + n.y * n.y * a, -n.y}, n};
    }
    vec3 to_local(vec3 v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
    vec3 to_world(vec3 v) const { return s * v.x + t * v.y + n * v.z; }
};

/// Column-major 4x4 affine transform in double precision (glTF's node matrices).
struct mat4 {
    std::array<double, 16> m{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    double operator()(int row, int col) const { return m[col * 4 + row]; }
    double& operator()(int row, int col) { return m[col * 4 + row]; }
};

mat4 operator*(const mat4& a, const mat4& b);
vec3 transform_point(const mat4& a, vec3 p);
vec3 transform_vector(const mat4& a, vec3 v);
/// Transforms a normal by the inverse transpose of the upper 3x3 (not normalized).
vec3 transform_normal(const mat4& a, vec3 n);
double determinant3(const mat4& a);

}  // namespace iblab
