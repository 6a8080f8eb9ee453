#include "core/math.h"

namespace iblab {

mat4 operator*(const mat4& a, const mat4& b) {
    mat4 r;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
            double sum = 0;
            for (int k = 0; k < 4; ++k) sum += a(i, k) * b(k, j);
            r(i, j) = sum;
        }
    return r;
}

vec3 transform_point(const mat4& a, vec3 p) {
    double out[3];
    for (int i = 0; i < 3; ++i)
        out[i] = a(i, 0) * double(p.x) + a(i, 1) * double(p.y) + a(i, 2) * double(p.z) + a(i, 3);
    return {float(out[0]), float(out[1]), float(out[2])};
}

vec3 transform_vector(const mat4& a, vec3 v) {
    double out[3];
    for (int i = 0; i < 3; ++i)
        out[i] = a(i, 0) * double(v.x) + a(i, 1) * double(v.y) + a(i, 2) * double(v.z);
    return {float(out[0]), float(out[1]), float(out[2])};
}

double determinant3(const mat4& a) {
    return a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
           a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
           a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
}

vec3 transform_normal(const mat4& a, vec3 n) {
    // The inverse transpose equals the cofactor matrix over the determinant; the scale is
    // dropped by normalization, but the sign is kept so that mirrored nodes stay consistent.
    double c[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            c[i][j] = a(i1, j1) * a(i2, j2) - a(i1, j2) * a(i2, j1);
        }
    double sign = determinant3(a) < 0 ? -1.0 : 1.0;
    double out[3];
    for (int i = 0; i < 3; ++i)
        out[i] = sign * (c[i][0] * double(n.x) + c[i][1] * double(n.y) + c[i][2] * double(n.z));
    return {float(out[0]), float(out[1]), float(out[2])};
}

}  // namespace iblab
