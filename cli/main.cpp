// The one `iblab` command: parses arguments and calls the library's command functions.
#include <fmt/core.h>

#include <CLI/CLI.hpp>

#include "renderer/error.h"
#include "renderer/render_command.h"
#include "version.h"

namespace {

void add_render(CLI::App& app, iblab::render_command_options& o, std::string& integrator, std::string& aovs) {
    CLI::App* render = app.add_subcommand("render", "Render the ground truth of a scene");
    render->add_option("scene", o.scene.path, "Scene card (.json) or glTF (.gltf/.glb, with --env)")
        ->required();
    render->add_option("--env", o.scene.env_file,
                       "Environment map (required with a glTF; overrides the card's)");
    render->add_option("-o,--output", o.output, "Output EXR; also writes OUTPUT.json and a .png preview")
        ->capture_default_str();
    render->add_option("--spp", o.render.spp, "Samples per pixel")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    render->add_option("--time", o.render.time_budget, "Time budget in seconds (whole passes)")
        ->check(CLI::PositiveNumber);
    render->add_option("--threads", o.render.threads, "Worker threads (default: every core)")
        ->check(CLI::NonNegativeNumber);
    render
        ->add_option("--integrator", integrator, "path (global illumination) or direct (no interreflection)")
        ->check(CLI::IsMember({"path", "direct"}))
        ->capture_default_str();
    render->add_option("--max-depth", o.render.max_depth, "Most scattering events per path")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    render->add_option("--aov", aovs,
                       "Extra layers: albedo,normal,depth,ao,irradiance,visible_irradiance,variance");
    render
        ->add_option("--ao-distance", o.render.ao_distance, "Max distance of the AO rays (default: infinite)")
        ->check(CLI::PositiveNumber);
    render->add_option("--seed", o.render.seed, "Seed of the sample streams")->capture_default_str();
    render->add_option("--width", o.scene.width, "Film width (overrides the card)")
        ->check(CLI::PositiveNumber);
    render->add_option("--height", o.scene.height, "Film height (overrides the card)")
        ->check(CLI::PositiveNumber);
    render->add_flag("-q,--quiet", o.render.quiet, "No progress line");
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"iblab: how wrong real-time image-based lighting is, where, and why"};
    app.set_version_flag("--version", std::string("iblab ") + IBLAB_VERSION);
    app.require_subcommand(1);
    iblab::render_command_options render_options;
    std::string integrator = "path", aovs;
    add_render(app, render_options, integrator, aovs);
    CLI11_PARSE(app, argc, argv);
    try {
        if (app.got_subcommand("render")) {
            render_options.render.integrator =
                integrator == "direct" ? iblab::integrator_type::direct : iblab::integrator_type::path;
            render_options.render.aovs = iblab::parse_aovs(aovs);
            bool spp_given = app.get_subcommand("render")->count("--spp") > 0;
            if (render_options.render.time_budget > 0 && !spp_given)
                render_options.render.spp = std::numeric_limits<int>::max();
            iblab::render_command(render_options);
        }
    } catch (const std::exception& e) {
        fmt::print(stderr, "iblab: error: {}\n", e.what());
        return 1;
    }
    return 0;
}
