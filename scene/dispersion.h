// Dispersion as KHR_materials_dispersion defines it: the R, G and B channels are three
// wavelengths, Fraunhofer's C, d and F lines, so that green uses the material's IOR (n_d)
// and the red-blue spread is (n_d - 1) / V, as the extension's real-time recipe has it.
#pragma once

#include <algorithm>
#include <array>

namespace iblab {

/// Wavelengths of the R, G and B channels in nm.
inline constexpr std::array<float, 3> channel_wavelengths_nm = {656.3f, 587.6f, 486.1f};

/// The extension's IOR at a wavelength: max(n_d + (n_d - 1) / V (523655 / lambda^2 - 1.5168), 1),
/// from the two-term Cauchy equation through n_d with the Abbe number V.
inline float ior_at_wavelength(float ior_d, float abbe, float lambda_nm) {
    return std::max(ior_d + (ior_d - 1) / abbe * (523655.0f / (lambda_nm * lambda_nm) - 1.5168f), 1.0f);
}

/// The Abbe number from the extension's `dispersion` value (20 / V); 0 means no dispersion.
inline float abbe_from_dispersion(float dispersion) {
    return dispersion > 0 ? 20 / dispersion : 0;
}

}  // namespace iblab
