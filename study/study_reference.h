// The study's ground truth: the path integrator in two independent halves (seeds) run until a
// stated noise or for a stated time, the `direct` integrator (also in two halves) with the layers
// the decomposition reads, and the path tracer's own convergence ladder. Cached on disk by a hash
// of the scene's files, the options and the program version.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "compare/metrics.h"
#include "core/image.h"
#include "renderer/build_identity.h"
#include "renderer/bvh.h"
#include "scene/scene.h"

namespace iblab {

struct reference_options {
    double noise_target = 0.01;  // relative standard error; used when time_budget is 0
    double time_budget = 0;      // seconds for both halves together; 0: run to noise_target
    double max_seconds = 900;    // with a noise target: stop there even if it is not met
    int max_spp_per_half = 1 << 16;
    int max_depth = 64;
    int direct_spp = 64;  // per half of the direct render
    int threads = 0;
    bool fresh = false;     // ignore (and overwrite) a cached reference
    std::string cache_dir;  // empty: default_cache_dir()
    // The path halves from a farm's plan folder (`iblab farm`, farm/references.h) instead of
    // rendering them; the direct render and the ladder are still rendered here.
    std::string farm_plan;
};

/// One rung of the convergence ladder: a path render of `spp` samples, independent of the halves.
struct ladder_step {
    int spp = 0;
    double seconds = 0;
    image beauty;
};

/// A direct render's beauty and layers.
struct direct_half {
    image beauty, ao, irradiance, visible_irradiance, albedo;
};

struct study_reference {
    image half_a, half_b, average;  // path integrator: the halves and their average
    int spp_per_half = 0;
    double seconds = 0;                      // both halves
    double noise = 0;                        // median over object pixels of the relative standard error
    direct_half direct_a, direct_b, direct;  // direct = the average of the halves
    int direct_spp = 0;                      // per half
    double direct_seconds = 0;
    image material_id, mesh_id;  // one channel, the renderer's id layers
    std::vector<ladder_step> ladder;
    double noise_target = 0, time_budget = 0;  // what it was asked for
    std::string farm_plan;                     // where the halves came from ("": rendered here)
    std::vector<std::string> farm_halves;      // the farm's merged EXRs, seed 0 and seed 1
    bool cached = false;
    std::string cache_key;
};

/// $XDG_CACHE_HOME/iblab/study, else $HOME/.cache/iblab/study, else /tmp/iblab-cache/study.
std::string default_cache_dir();

/// A hash of everything the reference depends on: the card and every file it names (glTF,
/// buffers, images, the environment map), the farm's halves if they come from a farm, the film,
/// the options, the program version and the renderer's build identity (renderer/build_identity.h),
/// so that a changed renderer is never answered with an older reference.
std::string reference_cache_key(const std::string& card, const scene& s, const reference_options& options,
                                const std::vector<std::string>& farm_halves = {},
                                std::string_view build_identity = renderer_build_identity());

/// The relative standard error of R = (A + B) / 2 per object pixel, |A - B| / (A + B) of the
/// luminance, its median over the mask divided by 0.6745 (the median of |N(0, 1)|, so that a
/// one-draw estimate per pixel gives the median standard error for Gaussian noise).
double reference_noise(const image& a, const image& b, const pixel_mask& objects);

/// Every pixel that is not pure background in the id layer.
pixel_mask object_mask(const image& material_id);
/// The pixels wholly of material `index` (none of a mixed pixel's).
pixel_mask material_mask(const image& material_id, int index);

/// The ladder of a farm's reference stops at this fraction of its spp per half (the largest power
/// of 4 within it): the halves are rendered elsewhere, and a ladder up to their own spp would cost
/// this machine more than half of one of them.
inline constexpr int farm_ladder_divisor = 16;

/// The reference of a scene, from the cache or rendered (and then cached). With
/// options.farm_plan, the halves are the farm's merged renders of `card`, checked to be of this
/// scene (its content, film, integrator and depth): an iblab::error names the file and what differs,
/// or what the farm has not finished.
study_reference make_reference(const scene& s, const bvh& accel, const std::string& card,
                               const reference_options& options,
                               const std::function<void(const std::string&)>& progress);

}  // namespace iblab
