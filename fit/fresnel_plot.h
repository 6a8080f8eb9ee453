// The Fresnel plot of every fit: F against the incident angle (top) and each approximation's
// error against the exact Fresnel (bottom). C++ computes every curve; fit/plot_fresnel.py,
// run by /usr/bin/python3 with matplotlib, only draws them.
#pragma once

#include <string>

namespace iblab {

/// The Python that has matplotlib (Debian's python3-matplotlib), whatever is first on PATH.
inline constexpr const char* plot_python = "/usr/bin/python3";

/// Plots, over the incident angle 0..90 degrees (inside: the angle inside the glass, with the
/// critical angle marked), the exact Fresnel of `ior`, Schlick with the IOR's eta and power 5,
/// the lecture's power 10, and Schlick with the fitted eta and power, with the errors
/// (Schlick - exact) beneath. Writes a PNG to exactly `path`, whatever its extension (so that it
/// can be a write_outputs temporary). Throws iblab::error if the script, Python or matplotlib fails.
void write_fresnel_plot(const std::string& path, double ior, bool inside, double fitted_eta,
                        double fitted_power, const std::string& title);

}  // namespace iblab
