// The map's dominant light, cut out as a directional light that shadows can be traced for (the
// sun of an outdoor map, as engines take it from the sky for their shadow map), the rest of the
// map left to the irradiance tricks.
#pragma once

#include "scene/envmap.h"

namespace iblab {

struct dominant_light {
    bool found = false;
    vec3 direction;   // world, towards the light
    vec3 irradiance;  // on a surface facing it, unshadowed
    double solid_angle = 0, flux_fraction = 0;
    int texels = 0;
};

struct light_split {
    dominant_light light;
    envmap rest;  // the map with the light cut out (the map itself where none is found)
};

/// The texels at a tenth of the brightest one's luminance or more, if they span at most
/// max_dominant_solid_angle (or are at most four, a small map's sun): each one's luminance clamped to that
/// tenth (its colour kept), what is cut off summed into one directional light along their flux-weighted mean
/// direction. A map whose bright texels spread wider (an overcast sky, a lit wall) has no dominant light.
light_split split_dominant_light(const envmap& env);

inline constexpr double max_dominant_solid_angle = 0.01;  // sr: a cone of about 6.5 degrees

}  // namespace iblab
