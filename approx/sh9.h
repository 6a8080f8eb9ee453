// Ramamoorthi and Hanrahan's (2001) irradiance environment map: the environment projected onto
// 9 real spherical harmonics (CONVENTIONS.md section 3), and irradiance from their formula.
#pragma once

#include <array>
#include <string>

#include "core/enum_names.h"
#include "scene/envmap.h"

namespace iblab {

/// The basis of CONVENTIONS.md section 3, in its order: l = 0; l = 1, m = -1, 0, 1; l = 2, m = -2..2.
std::array<float, 9> sh9_basis(vec3 d);
inline constexpr const char* sh9_basis_name =
    "real SH, no Condon-Shortley phase, Ramamoorthi-Hanrahan z-up frame mapped by (x_RH, y_RH, z_RH) = (z, "
    "x, y): "
    "0.282095; 0.488603 x, 0.488603 y, 0.488603 z; 1.092548 zx, 1.092548 xy, 0.315392 (3y^2 - 1), 1.092548 "
    "yz, "
    "0.546274 (z^2 - x^2)";

/// Band of coefficient k: 0, 1, 1, 1, 2, 2, 2, 2, 2.
inline int sh9_band(int k) {
    return k == 0 ? 0 : (k < 4 ? 1 : 2);
}

struct sh9 {
    std::array<vec3, 9> coefficients{};  // L_lm = integral of L(w) Y_lm(w) dw, per channel
};

/// Projects a map texel by texel with exact texel solid angles, Y averaged over 2 x 2 points
/// of each texel (exact for a lat-long map's basis integrals); for a lat-long map, the sum
/// factored into per-row and per-column parts (milliseconds for 1024 x 512).
sh9 project_sh9(const envmap& env);

/// The same sum as a plain loop over texels and points: the oracle project_sh9 is held to.
sh9 project_sh9_reference(const envmap& env);

/// The irradiance map of the coefficients: a lat-long map of width x height holding E at each
/// texel's centre as the bilinear lookup places it (CONVENTIONS.md section 2).
envmap sh9_irradiance_map(const sh9& light, int width, int height, std::array<float, 3> window = {1, 1, 1});

/// E(n) = sum over l, m of A_l L_lm Y_lm(n), A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4, each band
/// also scaled by window[l].
vec3 sh9_irradiance(const sh9& light, vec3 n, std::array<float, 3> window = {1, 1, 1});

/// Band windows against ringing (Sloan 2008, "Stupid Spherical Harmonics Tricks").
enum class sh_window { none, hann, lanczos, non_negative };
inline constexpr std::array sh_window_names = {"none", "hann", "lanczos", "non-negative"};
template <>
inline constexpr auto& enum_names<sh_window> = sh_window_names;

/// The window's weights per band. non_negative: the mildest Hann-shaped window, w_l =
/// (1 + cos(pi l / h)) / 2 with the largest h, under which E is nowhere negative.
std::array<float, 3> sh9_window_weights(const sh9& light, sh_window window);

}  // namespace iblab
