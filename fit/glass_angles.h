// The angles at which a scene's camera sees its glass: the incident cosines at the dielectric
// pixels, outside-in or from inside, and their histogram, the measure of `iblab fit fresnel
// --weight scene:CARD`.
#pragma once

#include <vector>

#include "renderer/bvh.h"
#include "scene/scene.h"

namespace iblab {

struct glass_angles {
    std::vector<double> cosines;  // one per glass pixel counted, row by row
    int pixels = 0;               // of the film
    int glass_pixels = 0;         // whose camera ray first meets a dielectric
    int lost_inside = 0;          // inside: glass pixels whose refracted ray met no glass from inside
};

/// One camera ray per pixel, the ground truth's first sample (seed 0, the film point of
/// film_sample). Outside (inside = false): the incident cosine at the first hit, where it is on a
/// dielectric. Inside: the ray refracted there, traced to where it meets a dielectric from inside,
/// and the incident cosine there. Cosines are with the normal the renderer's Fresnel uses
/// (dielectric_normal) and the material's IOR (at its d line for a dispersive one).
glass_angles scene_glass_angles(const scene& s, const bvh& accel, bool inside);

/// Counts of the cosines in `bins` equal bins over [0, 1].
std::vector<double> cos_histogram(const std::vector<double>& cosines, int bins);

}  // namespace iblab
