#include "approx/irradiance_command.h"

#include <fmt/core.h>

#include "approx/irradiance_convolve.h"
#include "core/error.h"
#include "core/image.h"
#include "core/output_files.h"
#include "core/stopwatch.h"
#include "core/version.h"

namespace iblab {

irradiance_result run_irradiance(const irradiance_options& options) {
    if (options.width < 2 || options.height < 1 || options.width > 16384 || options.height > 8192)
        throw error("--size", fmt::format("{}x{} is out of range", options.width, options.height));
    irradiance_result r;
    r.options = options;
    envmap env = load_envmap(options.input, options.format);
    r.input_layout = env.layout;

    auto start = stopwatch_clock::now();
    r.light = project_sh9(env);
    r.seconds_sh_projection = seconds_since(start);
    r.window = sh9_window_weights(r.light, options.window);

    start = stopwatch_clock::now();
    if (options.method == irradiance_method::convolve) {
        r.irradiance = convolve_irradiance(env, options.width, options.height);
    } else {
        r.irradiance = sh9_irradiance_map(r.light, options.width, options.height, r.window);
    }
    r.seconds_map = seconds_since(start);

    r.min_value = INFINITY;
    size_t negative = 0;
    for (vec3 e : r.irradiance.texels) {
        r.min_value = std::min(r.min_value, std::min(e.x, std::min(e.y, e.z)));
        negative += e.x < 0 || e.y < 0 || e.z < 0;
    }
    r.negative_fraction = double(negative) / double(r.irradiance.texels.size());
    return r;
}

nlohmann::json to_json(const irradiance_result& r) {
    const irradiance_options& o = r.options;
    nlohmann::json coefficients = nlohmann::json::array();
    for (vec3 c : r.light.coefficients) coefficients.push_back({c.x, c.y, c.z});
    return {
        {"program", "iblab irradiance"},
        {"version", IBLAB_VERSION},
        {"input", o.input},
        {"input_layout", to_string(r.input_layout)},
        {"method", to_string(o.method)},
        {"window", to_string(o.window)},
        {"window_weights", r.window},
        {"output_layout", "latlong"},
        {"width", o.width},
        {"height", o.height},
        {"sh9", coefficients},
        {"basis", sh9_basis_name},
        {"min_value", r.min_value},
        {"negative_fraction", r.negative_fraction},
        {"seconds_sh_projection", r.seconds_sh_projection},
        {o.method == irradiance_method::sh9 ? "seconds_sh_evaluation" : "seconds_convolution", r.seconds_map},
    };
}

void irradiance_command(const irradiance_options& options) {
    check_exr_output(options.output);
    check_outputs_apart({options.output, options.output + ".json"}, {options.input});
    irradiance_result r = run_irradiance(options);
    image out = envmap_image(r.irradiance);
    nlohmann::json info = to_json(r);
    write_outputs(
        {{options.output,
          [&](const std::string& p) {
              write_exr(p, {{"", &out}});
          }},
         {options.output + ".json", [&](const std::string& p) { write_text(p, info.dump(2) + "\n"); }}});
}

}  // namespace iblab
