// `iblab sweep`: stability sweeps. Each varies the one quantity that breaks a method of the
// lecture, measures every method against the exact formula or the ground truth along it, and
// charts the error, the swept values where each method first crosses a stated threshold, and a
// paragraph of what breaks where, computed from those numbers. No output may hold a NaN or an
// Inf: every result counts its non-finite values, and a test holds that count at 0.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/enum_names.h"
#include "scene/envmap.h"
#include "scene/scene.h"

namespace iblab {

enum class sweep_kind { fresnel, sh_ringing, ao_separation, refraction, parallax, tessellation, sampling };
inline constexpr std::array sweep_kind_names = {"fresnel",  "sh-ringing",   "ao-separation", "refraction",
                                                "parallax", "tessellation", "sampling"};
template <>
inline constexpr auto& enum_names<sweep_kind> = sweep_kind_names;
/// Whether the sweep is lit by an environment map (sweep_options::env): the Fresnel and refraction
/// sweeps compare formulas and directions only.
inline constexpr std::array sweep_kind_lit = {false, true, true, false, true, true, true};
static_assert(sweep_kind_lit.size() == sweep_kind_names.size());

struct sweep_options {
    sweep_kind kind = sweep_kind::fresnel;
    bool quick = false;  // reduced sizes: each sweep in well under a minute on 2 cores
    std::string env;     // environment map of the sweeps that light with one; empty: a bundled map
};

/// One curve: a method's value (usually its error) at each swept value.
struct sweep_series {
    std::string label;
    std::vector<double> x, y;
};

/// One chart (DIR/NAME.svg and DIR/NAME.png).
struct sweep_chart {
    std::string name, title, xlabel, ylabel;
    bool log_x = false, log_y = false;
    std::vector<sweep_series> series;
    std::vector<double> markers;  // vertical lines (e.g. the critical angle)
    std::string marker_label;
};

/// Where a method's error first exceeds a threshold along the sweep (linear between grid
/// points); empty: it never does over the swept range.
struct sweep_crossing {
    std::string method, condition, metric;
    double threshold = 0;
    std::optional<double> at;
};

struct sweep_result {
    sweep_kind kind = sweep_kind::fresnel;
    bool quick = false;
    std::string swept;  // what is swept, in words, with its unit
    std::vector<sweep_chart> charts;
    std::vector<sweep_crossing> crossings;
    nlohmann::json details = nlohmann::json::object();  // the sweep's own numbers (parameters, fits)
    uint64_t dropped_samples = 0;                       // non-finite samples a renderer dropped
    int non_finite = 0;   // over every number above, and the dropped samples: must be 0
    std::string summary;  // the paragraph of summary.txt
    double seconds = 0;
};

/// Runs one sweep: pure computation (reads the environment map if the sweep needs one).
/// Throws iblab::error on bad options or an unreadable map.
sweep_result run_sweep(const sweep_options& options);

nlohmann::json to_json(const sweep_result& result);

/// A crossing as JSON: where it never happens, `first_exceeds_at` is null with a note saying so.
nlohmann::json to_json(const sweep_crossing& crossing);

/// `iblab sweep NAME|all`: runs the sweep (or every sweep, each into DIR/NAME/) and writes
/// DIR/results.json, DIR/NAME.svg and .png per chart and DIR/summary.txt, all or nothing (a
/// temporary folder, then renamed). Throws iblab::error, also when a non-finite value is found.
struct sweep_command_options {
    std::string name = "all";  // a sweep_kind name or "all"
    sweep_options sweep;
    std::string output;
};
void sweep_command(const sweep_command_options& options);

/// The charts of one result as FOLDER/NAME.svg and FOLDER/NAME.png (sweep/plot_sweep.py, run
/// by /usr/bin/python3 with matplotlib). Throws iblab::error when the script fails.
void write_sweep_charts(const sweep_result& result, const std::string& folder);

// The shared pieces of the sweeps (sweep/sweep.cpp).

/// The first swept value at which y exceeds `threshold` (linear between the grid points).
std::optional<double> first_crossing(const std::vector<double>& x, const std::vector<double>& y,
                                     double threshold);

/// `n` values from a to b evenly (n >= 2), and `n` values from a to b evenly in log.
std::vector<double> linear_grid(double a, double b, int n);
std::vector<double> log_grid(double a, double b, int n);

/// Counts the non-finite numbers in the charts, the crossings and the details.
int count_non_finite(const sweep_result& result);

/// "past 71.3 degrees" or "never", for the summaries.
std::string crossing_text(const std::optional<double>& at, const std::string& unit, int decimals = 1);

/// The largest y of a series and the x where it is.
struct series_peak {
    double x = 0, y = 0;
};
series_peak peak(const sweep_series& s);

// The sweeps, each in its own file.
sweep_result run_fresnel_sweep(const sweep_options& options);
sweep_result run_sh_ringing_sweep(const sweep_options& options);
sweep_result run_ao_separation_sweep(const sweep_options& options);
sweep_result run_refraction_sweep(const sweep_options& options);
sweep_result run_parallax_sweep(const sweep_options& options);
sweep_result run_tessellation_sweep(const sweep_options& options);
sweep_result run_sampling_sweep(const sweep_options& options);

/// The bundled map the lit sweeps use without --env.
std::string default_sweep_env();

/// A map split into itself with a round sun cut out (the sun's texels black) and the sun alone
/// (1 in its texels: those whose centre is within `radius_deg` of `direction`, map frame), with
/// the map's mean radiance (channel average, solid-angle weighted). Painting a sun of radiance S
/// in is `without_sun + S sun_only`.
struct painted_sun {
    envmap without_sun, sun_only;
    double map_mean = 0, solid_angle = 0;
    int texels = 0;
};
painted_sun paint_sun(const envmap& map, vec3 direction, double radius_deg);

/// The map's mean radiance over the sphere (channel average, solid-angle weighted).
double mean_radiance(const envmap& map);

/// A ray travelling along d (d.y < 0) through a glass slab of faces normal to +Y, refracted
/// exactly at both faces (renderer/fresnel.h): its direction inside, its exit direction, and how
/// far sideways the exit ray is from the straight line along d.
struct slab_exit {
    vec3 inside, direction;
    double offset = 0;
};
slab_exit trace_slab(vec3 d, double ior, double thickness);

/// The exit direction of a ray along -Z at height `impact` (0..1) through a unit glass sphere at
/// the origin, refracted exactly in and out.
vec3 trace_sphere(double impact, double ior);

/// Where a ray from p (inside) along r leaves the cube [-half, half]^3.
vec3 exit_point_of_box(vec3 p, vec3 r, double half);

/// The sun the lit sweeps paint in: its elevation, azimuth (from +X towards +Z) and radius.
inline constexpr double sweep_sun_elevation_deg = 35, sweep_sun_azimuth_deg = 60, sweep_sun_radius_deg = 3;

/// The lit sweeps' map (options.env, else the bundled one), unrotated, with that sun cut out.
struct sweep_env {
    std::string path, file_name;
    envmap map;
    vec3 sun_direction;
    painted_sun sun;
};
sweep_env load_sweep_env(const sweep_options& options);

/// The icosahedron's faces split `level` times (20 x 4^level triangles), every vertex on the
/// unit sphere, its normal the position; triangles counter-clockwise seen from outside.
mesh icosphere(int level);

/// The direction at an elevation above the horizon and an azimuth from +X towards +Z (degrees).
vec3 direction_from_degrees(double elevation_deg, double azimuth_deg);

}  // namespace iblab
