#include "approx/approx_command.h"

#include "core/error.h"
#include "core/output_files.h"
#include "core/version.h"
#include "renderer/render_command.h"

namespace iblab {

approx_command_result run_approx(const approx_command_options& options) {
    scene s = load_scene(options.scene);
    check_outputs_apart({options.output, options.output + ".json"}, {options.scene.path, s.env.file});
    bvh accel(s);
    return {options, s.film.width, s.film.height, render_approx(s, accel, options.approx)};
}

nlohmann::json to_json(const approx_command_result& r) {
    const approx_options& o = r.options.approx;
    const approx_result& frame = r.frame;
    return {
        {"program", "iblab approx"},
        {"version", IBLAB_VERSION},
        {"scene", r.options.scene.path},
        {"film", {{"width", r.width}, {"height", r.height}}},
        {"options",
         {{"irradiance", to_string(o.irradiance)},
          {"window", to_string(o.window)},
          {"ao", to_string(o.ao)},
          {"fresnel", to_string(o.fresnel)},
          {"fresnel_power", o.fresnel_power},
          {"eta", o.eta ? nlohmann::json(*o.eta) : nlohmann::json("from the material")},
          {"etas",
           o.etas ? nlohmann::json({o.etas->x, o.etas->y, o.etas->z}) : nlohmann::json("from the material")},
          {"spp", o.spp},
          {"ao_rays", o.ao_rays},
          {"style", to_string(o.style)},
          {"shading", to_string(o.shading)},
          {"eval", to_string(o.eval)},
          {"lookup", to_string(o.lookup.filter)},
          {"max_anisotropy", o.lookup.max_anisotropy},
          {"lod_bias", o.lookup.lod_bias},
          {"secondary", to_string(o.secondary)},
          {"max_glass_segments", o.max_glass_segments},
          {"probes", to_string(o.probes.projection)},
          {"diffuse_probes", o.probes.diffuse},
          {"traced_lights", o.traced_lights},
          {"probe_size", o.probes.face_size},
          {"probe_spp", o.probes.spp}}},
        {"seed", o.seed},
        {"seconds_sh_projection", frame.seconds_sh_projection},
        {"seconds_convolution", frame.seconds_convolution},
        {"seconds_ao_bake", frame.seconds_ao_bake},
        {"seconds_glossy_prefilter", frame.seconds_glossy_prefilter},
        {"seconds_mip_chains", frame.seconds_mip_chains},
        {"seconds_probes", frame.seconds_probes},
        {"seconds_shading", frame.seconds_shading},
    };
}

void approx_command(const approx_command_options& options) {
    check_exr_output(options.output);
    approx_command_result r = run_approx(options);
    nlohmann::json info = to_json(r);
    const image& beauty = r.frame.beauty;
    write_outputs(
        {{options.output,
          [&](const std::string& p) {
              write_exr(p, {{"", &beauty}});
          }},
         preview_output(options.output, beauty),
         {options.output + ".json", [&](const std::string& p) { write_text(p, info.dump(2) + "\n"); }}});
}

}  // namespace iblab
