// Deterministic random numbers: every (pixel, sample index) has its own seeded stream, so an
// image is bit-identical for a seed whatever the thread count or tile order.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "core/math.h"

namespace iblab {

/// 64-bit finalizer (the MurmurHash3 / SplitMix64 mix).
constexpr uint64_t mix64(uint64_t x) {
    x ^= x >> 33;
    x *= 0xff51afd7ed558ccdull;
    x ^= x >> 33;
    x *= 0xc4ceb9fe1a85ec53ull;
    x ^= x >> 33;
    return x;
}
constexpr uint64_t hash(uint64_t a, uint64_t b) {
    return mix64(a ^ mix64(b + 0x9e3779b97f4a7c15ull));
}

/// PCG32 (O'Neill 2014): XSH-RR output of a 64-bit LCG, one stream per sequence number.
struct pcg32 {
    uint64_t state = 0, inc = 1;
    pcg32() = default;
    pcg32(uint64_t seed, uint64_t sequence) : inc((sequence << 1) | 1) {
        next();
        state += seed;
        next();
    }
    uint32_t next() {
        uint64_t old = state;
        state = old * 6364136223846793005ull + inc;
        uint32_t xorshifted = uint32_t(((old >> 18) ^ old) >> 27);
        uint32_t rot = uint32_t(old >> 59);
        return (xorshifted >> rot) | (xorshifted << ((32 - rot) & 31));
    }
};

/// Maps 32 random bits to [0, 1) (largest value 1 - 2^-24, never 1).
constexpr float to_unit_float(uint32_t bits) {
    return float(bits >> 8) * 0x1p-24f;
}

/// The sampler's dimensions: which 2D draw of a (pixel, sample index) decides what. Each
/// bounce owns a fixed block of draws whether it uses them or not, so that no two decisions
/// share a dimension whatever the path does (a path that escapes shifts nothing else; the ways
/// a path splits into, at its camera ray's dielectric and at its first dispersive surface, go
/// on with the same draws), and the decisions that matter most get the best-stratified draws:
/// the film point, then the first bounces' light and BSDF samples (see sampler).
/// Two draws are stratified jointly with the film point (film_joint_draw2d), where the integrand
/// couples them with it: a glossy lobe seen from the camera turns across the pixel with the film
/// point (the view direction and the normal under it do), and a surface seen in a curved mirror
/// or through glass gathers the pixel's footprint magnified, shadow edges and all. Measured,
/// variance per sample at 64 / 256 / 1024 spp: the default scene's rough gold -9% / -4% / -15%,
/// its mirror sphere -13% / -13% / -16%, its glass -6% / -7% / -14%; the film-joint light draw on
/// surfaces seen directly helped diffuse_sunlit at 64 spp and hurt it at 256 (-7%, +12%): not
/// used there. A path uses at most one film-joint draw (the light draws of the delta vertices
/// before it go unused): two would be the same dimensions scrambled apart, and correlate. Taking
/// a glass vertex's unused one for its lobe choice made the mirror sphere 7x noisier at 256 spp.
///
///   draw 0            camera: the film point in the pixel (film_sample, the first next2d())
///   draw 1 + 3b       bounce b's environment light sample: texel and point in it, one 2D warp;
///                     film_joint_draw2d where the camera sees the surface in mirrors or glass
///                     (b > 0, every vertex before it delta)
///   draw 2 + 3b       bounce b's BSDF direction; film_joint_draw2d at bounce 0 on a glossy
///                     surface
///   draw 3 + 3b       x: bounce b's BSDF lobe (reflect or refract); y: its Russian roulette
///
/// The first-hit layers (ao, irradiance, visible_irradiance) draw from a stream of their own
/// (another seed), so that asking for them leaves the beauty image unchanged:
///   draw 0            the cosine-weighted direction (the ao ray and the BSDF-side estimate)
///   draw 1            the environment light sample
/// The approximations (approx_render: film point, then ao) and ao_bake (its ray) draw in turn
/// with next2d().
namespace sample_dimension {
inline constexpr int film = 0;
inline constexpr int per_bounce = 3;
constexpr int light(int bounce) {
    return 1 + per_bounce * bounce;
}
constexpr int bsdf(int bounce) {
    return 2 + per_bounce * bounce;
}
constexpr int lobe_and_roulette(int bounce) {
    return 3 + per_bounce * bounce;
}
inline constexpr int aov_cosine = 0, aov_light = 1;
}  // namespace sample_dimension

/// The samples of one (pixel, sample index): its first draws are an Owen-scrambled Sobol
/// (0,2)-sequence, padded with a fresh shuffle and scramble per draw (Burley 2020, "Practical
/// Hash-based Owen Scrambling"); later draws are hashes of (pixel, sample index, draw), where
/// stratification no longer pays for its cost. Any draw can be asked for by its number
/// (draw2d), so that every decision has a dimension of its own (sample_dimension).
class sampler {
  public:
    sampler() = default;  // a placeholder, to be assigned a real stream
    sampler(uint64_t seed, uint64_t pixel, uint32_t sample_index);
    /// The samplers of up to batch_size pixels for one sample index: the constructor's streams,
    /// with their first `ahead` draws (precomputed_draws, or fewer for a caller that uses fewer)
    /// computed ahead, side by side (in SIMD where the CPU has it).
    static constexpr size_t batch_size = 16;
    static void make_batch(uint64_t seed, std::span<const uint64_t> pixels, uint32_t sample_index,
                           std::span<sampler> out, int ahead = precomputed_draws);

    /// Draw number `draw` of this stream.
    vec2 draw2d(int draw) const {
        if (draw < precomputed_) return stratified_[size_t(draw)];
        return draw < stratified_draws ? scrambled_sobol(draw) : hashed(draw);
    }
    /// Draw number `draw` as dimensions 2 and 3 of the film point's own Owen-scrambled Sobol
    /// sequence (the film's index shuffle, scrambles of its own), so that with the film point
    /// (draw 0) it is one 4D point: the first 2^m samples are a (t,m,4)-net with t <= 3 for every
    /// m <= 12. Its own 2D projection has t <= 2 there, where draw2d's is a (0,2)-sequence: better
    /// where the integrand couples the two draws, worse where it does not.
    vec2 film_joint_draw2d(int draw) const;
    /// The next draw in turn, from draw 0.
    vec2 next2d() { return draw2d(draw_++); }

    /// Eight bounces' worth of Sobol draws: camera, bounces 0 to 7. Two were too few
    /// behind glass: a floor seen through a glass ball is met at bounce 2, and hashed draws there
    /// left the ball's pixels 1.5x noisier than Cycles' (bench_cycles, glass_sphere, direct).
    static constexpr int stratified_draws = sample_dimension::light(8);
    /// What make_batch computes ahead: the draws every camera sample that hits uses (film, and
    /// bounce 0's light, BSDF and lobe draws).
    static constexpr int precomputed_draws = sample_dimension::lobe_and_roulette(0) + 1;

  private:
    vec2 scrambled_sobol(int draw) const;
    vec2 hashed(int draw) const;

    uint64_t pixel_seed_ = 0;
    uint64_t stream_seed_ = 0;     // the pixel's seed hashed with the sample index
    uint32_t reversed_index_ = 0;  // the sample index, bit-reversed
    int draw_ = 0;
    int precomputed_ = 0;  // the draws already in stratified_ (make_batch: precomputed_draws)
    std::array<vec2, precomputed_draws> stratified_;
};

/// The 2D Sobol point of an index, before scrambling (dimensions 0 and 1).
vec2 sobol_2d(uint32_t index);
/// Dimensions 2 and 3 of the Sobol point of an index, before scrambling (Joe and Kuo's
/// direction numbers, their d = 3 and 4).
vec2 sobol_2d_dimensions_2_3(uint32_t index);

}  // namespace iblab
