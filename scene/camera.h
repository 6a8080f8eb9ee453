// The pinhole camera of CONVENTIONS.md section 1, and the film.
#pragma once

#include "core/math.h"

namespace iblab {

struct film {
    int width = 640, height = 480;
};

/// Looks down its local -Z with +Y up; yfov is the full vertical field of view.
struct camera {
    vec3 position;
    vec3 right{1, 0, 0}, up{0, 1, 0}, forward{0, 0, -1};  // world_from_camera's rotation
    float yfov = 40 * pi / 180;
};

camera look_at(vec3 eye, vec3 target, vec3 up, float yfov);

/// The unit direction through film point (x, y) in pixels: (0, 0) the top-left corner of the
/// film, (width, height) the bottom-right. The aspect comes from the film, not the glTF.
/// tan_half is tan(yfov / 2), computed once per image.
inline vec3 camera_direction(const camera& c, const film& f, float x, float y, float tan_half) {
    float sx = (2 * x / float(f.width) - 1) * tan_half * float(f.width) / float(f.height);
    float sy = (1 - 2 * y / float(f.height)) * tan_half;
    return normalize(c.right * sx + c.up * sy + c.forward);
}

inline vec3 camera_direction(const camera& c, const film& f, float x, float y) {
    return camera_direction(c, f, x, y, std::tan(c.yfov / 2));
}

}  // namespace iblab
