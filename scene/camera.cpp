#include "scene/camera.h"

namespace iblab {

camera look_at(vec3 eye, vec3 target, vec3 up, float yfov) {
    camera c;
    c.position = eye;
    c.forward = normalize(target - eye);
    c.right = normalize(cross(c.forward, up));
    c.up = cross(c.right, c.forward);
    c.yfov = yfov;
    return c;
}

}  // namespace iblab
