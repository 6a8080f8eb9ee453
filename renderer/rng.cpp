#include "renderer/rng.h"

#include <array>

#include "core/error.h"

namespace iblab {

namespace {

constexpr uint32_t reverse_bits(uint32_t x) {
    x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
    x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
    x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
    return __builtin_bswap32(x);
}

// Laine and Karras (2011) hash: each output bit depends only on the input bits below it,
// so on bit-reversed values it permutes every aligned dyadic interval within its parent.
uint32_t laine_karras_permutation(uint32_t x, uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

// One Sobol dimension from its primitive polynomial of degree s (the bits a of its inner
// coefficients) and its first direction numbers m_1..m_s (Joe and Kuo 2008, "Constructing Sobol
// sequences with better two-dimensional projections"): m_k = 2 a_1 m_(k-1) ^ ... ^
// 2^(s-1) a_(s-1) m_(k-s+1) ^ 2^s m_(k-s) ^ m_(k-s), and v_k = m_k 2^(32-k). The generator matrix
// is applied a byte at a time from tables of the XORs of every subset of 8 direction numbers; a
// second set holds them bit-reversed, the form that Owen scrambling works on.
struct sobol_dimension_tables {
    uint32_t bytes[4][256], reversed[4][256];
    constexpr sobol_dimension_tables(int s, uint32_t a, std::array<uint64_t, 3> initial)
        : bytes{}, reversed{} {
        uint64_t m[33] = {};
        for (int k = 1; k <= s; ++k) m[k] = initial[size_t(k - 1)];
        for (int k = s + 1; k <= 32; ++k) {
            uint64_t x = m[k - s] ^ (m[k - s] << s);
            for (int j = 1; j < s; ++j)
                if ((a >> (s - 1 - j)) & 1) x ^= m[k - j] << j;
            m[k] = x;
        }
        uint32_t v[32] = {};
        for (int k = 1; k <= 32; ++k) v[k - 1] = uint32_t(m[k] << (32 - k));
        for (int b = 0; b < 4; ++b)
            for (uint32_t x = 0; x < 256; ++x) {
                uint32_t r = 0;
                for (int bit = 0; bit < 8; ++bit)
                    if (x & (1u << bit)) r ^= v[8 * b + bit];
                bytes[b][x] = r;
                reversed[b][x] = reverse_bits(r);
            }
    }
};
// Dimension 1 (x + 1) pairs with the identity of dimension 0 into a (0,2)-sequence; dimensions
// 2 and 3 (Joe and Kuo's d = 3 and 4) carry on the film point's sequence into 4D.
constexpr sobol_dimension_tables sobol_dim1(1, 0, {1});
constexpr sobol_dimension_tables sobol_dim2(2, 1, {1, 3});
constexpr sobol_dimension_tables sobol_dim3(3, 1, {1, 3, 1});

constexpr uint32_t apply(const uint32_t (&table)[4][256], uint32_t index) {
    return table[0][index & 0xff] ^ table[1][(index >> 8) & 0xff] ^ table[2][(index >> 16) & 0xff] ^
           table[3][index >> 24];
}

// hash()'s inner mix of each stratified draw's index, computed once.
constexpr auto draw_hashes = [] {
    std::array<uint64_t, sampler::stratified_draws> h{};
    for (size_t i = 0; i < h.size(); ++i) h[i] = mix64(i + 0x9e3779b97f4a7c15ull);
    return h;
}();
static_assert(mix64(draw_hashes[1]) == hash(0, 1));

// The hash of stratified draw `draw` of a pixel's stream, hash(pixel_seed, draw): it seeds the
// draw's shuffle of the sample index (its low half) and its scrambles.
inline uint64_t draw_hash(uint64_t pixel_seed, int draw) {
    return mix64(pixel_seed ^ draw_hashes[size_t(draw)]);
}
// The sample index as a draw sees it: a nested uniform shuffle of its own, seeded by the draw's hash.
inline uint32_t shuffled_index(uint32_t reversed_index, uint64_t h) {
    return reverse_bits(laine_karras_permutation(reversed_index, uint32_t(h)));
}

// Stratified draw `draw` of a pixel's stream. Owen scrambling of v with seed s is
// reverse(permute(reverse(v), s)); written out here to skip the reversals that cancel: the
// index is shuffled, then each coordinate of its Sobol point scrambled.
inline void scrambled_sobol_draw(uint64_t pixel_seed, uint32_t reversed_index, int draw, vec2& u) {
    uint64_t h = draw_hash(pixel_seed, draw);
    uint32_t index = shuffled_index(reversed_index, h);
    uint32_t x = reverse_bits(laine_karras_permutation(index, uint32_t(h >> 32)));
    uint32_t y =
        reverse_bits(laine_karras_permutation(apply(sobol_dim1.reversed, index), uint32_t(mix64(h))));
    u = {to_unit_float(x), to_unit_float(y)};
}

// The first `ahead` stratified draws of a batch of pixels, in plain loops across the pixels that
// the compiler vectorizes; cloned for AVX-512 (64-bit multiplies and table gathers in SIMD) and for
// AVX2 (the 64-bit multiplies built of 32-bit ones) beside the plain x86-64 version. On a Zen 2
// EPYC (AVX2, no AVX-512) the AVX2 clone took the batch from 6.8% of a render's CPU time to 2.1%.
// Integer arithmetic until the last step: every clone gives the same bits.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void scrambled_sobol_batch(
    const uint64_t (&pixel_seeds)[sampler::batch_size], uint32_t reversed_index, int ahead,
    vec2 (&draws)[sampler::precomputed_draws][sampler::batch_size]) {
    for (int d = 0; d < ahead; ++d)
        for (size_t k = 0; k < sampler::batch_size; ++k)
            scrambled_sobol_draw(pixel_seeds[k], reversed_index, d, draws[d][k]);
}

}  // namespace

vec2 sobol_2d(uint32_t index) {
    return {to_unit_float(reverse_bits(index)), to_unit_float(apply(sobol_dim1.bytes, index))};
}

vec2 sobol_2d_dimensions_2_3(uint32_t index) {
    return {to_unit_float(apply(sobol_dim2.bytes, index)), to_unit_float(apply(sobol_dim3.bytes, index))};
}

sampler::sampler(uint64_t seed, uint64_t pixel, uint32_t sample_index)
    : pixel_seed_(hash(seed, pixel)),
      stream_seed_(hash(pixel_seed_, sample_index)),
      reversed_index_(reverse_bits(sample_index)) {}

vec2 sampler::scrambled_sobol(int draw) const {
    vec2 u;
    scrambled_sobol_draw(pixel_seed_, reversed_index_, draw, u);
    return u;
}

vec2 sampler::film_joint_draw2d(int draw) const {
    IBLAB_CHECK(draw > sample_dimension::film && draw < stratified_draws);
    // The film point's shuffled index, this draw's own scrambles.
    uint32_t index = shuffled_index(reversed_index_, draw_hash(pixel_seed_, sample_dimension::film));
    uint64_t h = draw_hash(pixel_seed_, draw);
    uint32_t x = reverse_bits(laine_karras_permutation(apply(sobol_dim2.reversed, index), uint32_t(h >> 32)));
    uint32_t y =
        reverse_bits(laine_karras_permutation(apply(sobol_dim3.reversed, index), uint32_t(mix64(h))));
    return {to_unit_float(x), to_unit_float(y)};
}

vec2 sampler::hashed(int draw) const {
    uint64_t h = hash(stream_seed_, uint64_t(draw));
    return {to_unit_float(uint32_t(h)), to_unit_float(uint32_t(h >> 32))};
}

void sampler::make_batch(uint64_t seed, std::span<const uint64_t> pixels, uint32_t sample_index,
                         std::span<sampler> out, int ahead) {
    IBLAB_CHECK(pixels.size() <= batch_size && out.size() >= pixels.size() && 0 <= ahead &&
                ahead <= precomputed_draws);
    uint64_t pixel_seeds[batch_size] = {};
    for (size_t k = 0; k < pixels.size(); ++k) pixel_seeds[k] = hash(seed, pixels[k]);
    vec2 draws[precomputed_draws][batch_size];
    scrambled_sobol_batch(pixel_seeds, reverse_bits(sample_index), ahead, draws);
    for (size_t k = 0; k < pixels.size(); ++k) {
        sampler& s = out[k];
        s = sampler();
        s.pixel_seed_ = pixel_seeds[k];
        s.reversed_index_ = reverse_bits(sample_index);
        s.stream_seed_ = hash(pixel_seeds[k], sample_index);
        s.precomputed_ = ahead;
        for (int d = 0; d < ahead; ++d) s.stratified_[size_t(d)] = draws[d][k];
    }
}

}  // namespace iblab
