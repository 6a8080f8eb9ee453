// The `iblab` command line: each subcommand is an add_X function that declares its options, each
// with the range of values that mean something stated where it is declared, and the call made
// once they parse; the options it binds are its function-local statics (one parse per program
// run). An option that the other choices leave unused is warned about, never silently ignored.
#include "cli/commands.h"

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include "approx/ao_bake.h"
#include "approx/approx_command.h"
#include "approx/envconvert.h"
#include "approx/irradiance_command.h"
#include "compare/compare_command.h"
#include "core/enum_names.h"
#include "core/error.h"
#include "core/version.h"
#include "farm/farm_command.h"
#include "farm/plan.h"
#include "fit/ao_bounce_command.h"
#include "fit/fit_command.h"
#include "fit/image_fit.h"
#include "renderer/merge_command.h"
#include "renderer/render_command.h"
#include "study/study.h"
#include "sweep/sweep.h"

namespace iblab::cli {

namespace {

/// Where a command that reports an exit status besides throwing (farm run and status: some shards
/// failed) puts it.
int* command_status = nullptr;

/// A number option's range: finite, and above `low` (or at least `low`, with `low_included`).
/// CLI11's PositiveNumber lets NaN and Inf through and names its range as 0 to 1.8e308. The
/// description (POSITIVE, NON-NEGATIVE or "> low") shows in the help after the type, and
/// tests/test_cli_options.cpp holds every numeric option to having one.
CLI::Validator above(double low, bool low_included) {
    std::string range = low != 0       ? fmt::format("a finite number above {}", low)
                        : low_included ? std::string("a non-negative number")
                                       : std::string("a positive number");
    return CLI::Validator(
        [low, low_included, range](std::string& text) {
            // as a float, the narrowest type an option has: 1e39 would be Inf there, 1e-50 zero
            double parsed = 0;
            bool number = CLI::detail::lexical_cast(text, parsed);
            double value = double(float(parsed));
            number = number && std::isfinite(value);
            if (number && (value > low || (low_included && value == low))) return std::string();
            return fmt::format("must be {}, not '{}'", range, text);
        },
        low != 0       ? fmt::format("> {}", low)
        : low_included ? "NON-NEGATIVE"
                       : "POSITIVE");
}
const CLI::Validator positive = above(0, false), non_negative = above(0, true);

/// A seed: any whole number from 0 to 2^64 - 1 (CLI11 would wrap -1 around to 2^64 - 1).
const CLI::Validator seed_range(
    [](std::string& text) {
        uint64_t value = 0;
        bool digits = !text.empty() &&
                      std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (digits && CLI::detail::lexical_cast(text, value)) return std::string();
        return fmt::format("must be a whole number from 0 to 18446744073709551615, not '{}'", text);
    },
    "NON-NEGATIVE");

/// An environment map's --format: a layout's name, or auto (from the aspect ratio).
const CLI::IsMember map_formats([] {
    std::vector<std::string> names = enum_name_list<env_layout>();
    names.insert(names.begin(), "auto");
    return names;
}());

/// A warning for an option that was given but that the command's other choices leave unused.
void warn_unused(const CLI::App* command, const std::string& option, bool unused, const std::string& why) {
    if (unused && command->count(option) > 0) warn(fmt::format("{}: {}; ignored", option, why));
}

/// An option naming a value of an enum: checked against the enum's names, parsed into `value`.
template <iblab::named_enum E>
CLI::Option* add_enum_option(CLI::App* app, const std::string& name, E& value, const std::string& help) {
    return app
        ->add_option_function<std::string>(
            name, [&value, name](const std::string& text) { value = iblab::parse_enum<E>(text, name); },
            help + " (default " + iblab::to_string(value) + ")")
        ->check(CLI::IsMember(enum_name_list<E>()));
}

/// "WxH" into width and height, both positive; "N" alone gives N and `square(N)` when `square`
/// is given.
void parse_size(const std::string& text, int& width, int& height, int (*square)(int) = nullptr) {
    char rest = 0;
    int n = std::sscanf(text.c_str(), "%dx%d%c", &width, &height, &rest);
    if (n == 1 && square && text.find('x') == std::string::npos) height = square(width);
    if ((n != 2 && !(n == 1 && square && text.find('x') == std::string::npos)) || width <= 0 || height <= 0)
        throw iblab::error("--size", fmt::format("expected WxH{} of positive whole numbers, not '{}'",
                                                 square ? " or N" : "", text));
}

void add_render(CLI::App& app) {
    static iblab::render_command_options o;
    static std::string aovs, sample_range;
    CLI::App* render = app.add_subcommand("render", "Render the ground truth of a scene");
    render->add_option("scene", o.scene.path, "Scene card (.json) or glTF (.gltf/.glb, with --env)")
        ->required();
    render->add_option("--env", o.scene.env_file,
                       "Environment map (required with a glTF; overrides the card's)");
    render->add_option("-o,--output", o.output, "Output EXR; also writes OUTPUT.json and a .png preview")
        ->capture_default_str();
    render->add_option("--spp", o.render.spp, "Samples per pixel")->check(positive)->capture_default_str();
    render->add_option("--time", o.render.time_budget, "Time budget in seconds (whole passes)")
        ->check(positive);
    render->add_option("--threads", o.render.threads, "Worker threads (default: every core)")
        ->check(non_negative);
    add_enum_option(render, "--integrator", o.render.integrator,
                    "Full global illumination, or direct light only (no interreflection)");
    add_enum_option(render, "--light-sampling", o.render.light,
                    "Environment light: MIS of light and BSDF samples, the BSDF's or the light's alone");
    render->add_option("--max-depth", o.render.max_depth, "Most scattering events per path")
        ->check(non_negative)
        ->capture_default_str();
    render->add_option("--aov", aovs, "Extra layers, comma-separated: " + enum_name_text<iblab::aov_kind>());
    render
        ->add_option("--ao-distance", o.render.ao_distance, "Max distance of the AO rays (default: infinite)")
        ->check(positive);
    render->add_option("--seed", o.render.seed, "Seed of the sample streams")
        ->check(seed_range)
        ->capture_default_str();
    render->add_option("--width", o.scene.width, "Film width (overrides the card)")->check(positive);
    render->add_option("--height", o.scene.height, "Film height (overrides the card)")->check(positive);
    render->add_flag("-q,--quiet", o.render.quiet, "No progress line");
    render->add_option("--sample-range", sample_range,
                       "A:B: only the sample indices A..B-1 of the --spp stream; writes OUTPUT.state for "
                       "iblab merge");
    render->add_option("--checkpoint", o.checkpoint, "Write the accumulated sums to this file (atomically)");
    render->add_option("--checkpoint-every", o.checkpoint_every, "Seconds between checkpoints")
        ->check(non_negative)
        ->capture_default_str();
    render->add_option("--resume", o.resume, "Continue the render of this checkpoint (and keep writing it)");
    render->callback([render] {
        o.render.aovs = iblab::parse_aovs(aovs);
        warn_unused(
            render, "--ao-distance",
            std::find(o.render.aovs.begin(), o.render.aovs.end(), iblab::aov_kind::ao) == o.render.aovs.end(),
            "only the ao layer (--aov ao) casts AO rays");
        warn_unused(render, "--checkpoint-every", o.checkpoint.empty() && o.resume.empty(),
                    "no --checkpoint or --resume file is written");
        if (!sample_range.empty())
            std::tie(o.render.sample_begin, o.render.sample_end) = iblab::parse_sample_range(sample_range);
        // a time budget alone renders as many passes as fit
        if (o.render.time_budget > 0 && render->count("--spp") == 0)
            o.render.spp = std::numeric_limits<int>::max();
        iblab::render_command(o);
    });
}

void add_merge(CLI::App& app) {
    static iblab::merge_options o;
    CLI::App* merge = app.add_subcommand("merge", "Join partial renders of sample ranges into one image");
    merge->add_option("parts", o.parts, "The outputs of iblab render --sample-range (any order)")->required();
    merge->add_option("-o,--output", o.output, "Output EXR; also writes OUTPUT.json, OUTPUT.state, a .png")
        ->required();
    merge->callback([] { iblab::merge_command(o); });
}

void add_irradiance(CLI::App& app) {
    static iblab::irradiance_options o;
    static std::string size = "128x64";
    CLI::App* irr = app.add_subcommand("irradiance", "Irradiance environment map (9-term SH or convolution)");
    irr->add_option("map", o.input, "Environment map (lat-long, cube or angular)")->required();
    irr->add_option("--format", o.format, "auto, latlong, cube or angular")
        ->check(map_formats)
        ->capture_default_str();
    add_enum_option(irr, "--method", o.method,
                    "9-term SH (Ramamoorthi-Hanrahan), or the brute-force convolution (the reference)");
    add_enum_option(irr, "--window", o.window, "SH ringing window");
    irr->add_option("--size", size, "Output lat-long size WxH")->capture_default_str();
    irr->add_option("-o,--output", o.output, "Output EXR; also writes OUTPUT.json")->capture_default_str();
    irr->callback([irr] {
        warn_unused(irr, "--window", o.method != iblab::irradiance_method::sh9,
                    "only --method sh9 is windowed");
        parse_size(size, o.width, o.height);
        iblab::irradiance_command(o);
    });
}

void add_envconvert(CLI::App& app) {
    static iblab::envconvert_options o;
    static std::string size;
    CLI::App* conv =
        app.add_subcommand("envconvert", "Convert an environment map between lat-long, cube and angular");
    conv->add_option("map", o.input, "Environment map")->required();
    conv->add_option("--format", o.format, "Layout of the input: auto, latlong, cube or angular")
        ->check(map_formats)
        ->capture_default_str();
    add_enum_option(conv, "--to", o.to, "Layout of the output (cube: a 4:3 horizontal cross)")->required();
    conv->add_option("--size", size,
                     "WxH (lat-long, angular) or N (cube face); default: about the input's texels");
    conv->add_option("-o,--output", o.output, "Output EXR; also writes OUTPUT.json")->required();
    conv->callback([] {
        if (!size.empty()) {
            auto latlong_height = [](int w) { return w / 2; };
            auto square = [](int w) { return w; };
            parse_size(size, o.width, o.height,
                       o.to == iblab::env_layout::latlong ? +latlong_height : +square);
        }
        iblab::envconvert_command(o);
    });
}

void add_bake_ao(CLI::App& app) {
    static std::string input, output;
    static iblab::ao_bake_options o;
    CLI::App* bake = app.add_subcommand("bake-ao", "Bake per-vertex ambient occlusion into a glTF (_AO)");
    bake->add_option("scene", input, "glTF (.gltf/.glb); the whole scene occludes")->required();
    bake->add_option("--rays", o.rays, "Rays per vertex")->check(positive)->capture_default_str();
    bake->add_option("--max-distance", o.max_distance, "Max distance of the rays (default: infinite)")
        ->check(positive);
    bake->add_option("--seed", o.seed, "Seed of the ray streams")->check(seed_range)->capture_default_str();
    bake->add_option("-o,--output", output, "Output .glb; also writes OUTPUT.json")->required();
    bake->callback([] { iblab::bake_ao_command(input, output, o); });
}

// "0.65,0.67,0.69": three numbers, each in --eta's range (the `positive` validator's).
iblab::vec3 parse_etas(const std::string& text) {
    std::vector<std::string> items = iblab::split_list(text);
    iblab::vec3 e;
    bool ok = items.size() == 3;
    for (size_t c = 0; ok && c < 3; ++c)
        ok = positive(items[c]).empty() && CLI::detail::lexical_cast(items[c], e[int(c)]);
    if (!ok)
        throw iblab::error("--etas",
                           "expected three positive numbers, e.g. 0.65,0.67,0.69, not '" + text + "'");
    return e;
}

void add_approx(CLI::App& app) {
    static iblab::approx_command_options options;
    static std::string etas, ramps;
    static float eta = 0;
    iblab::approx_options& o = options.approx;
    CLI::App* ap = app.add_subcommand("approx", "Render a scene with the lecture's real-time approximations");
    ap->add_option("scene", options.scene.path, "Scene card (.json) or glTF (.gltf/.glb, with --env)")
        ->required();
    ap->add_option("--env", options.scene.env_file, "Environment map (required with a glTF)");
    ap->add_option("-o,--output", options.output, "Output EXR; also writes OUTPUT.json and a .png preview")
        ->capture_default_str();
    add_enum_option(
        ap, "--irradiance", o.irradiance,
        "E(n): 9-term SH, the convolved map (bilinear), or the exact convolution per pixel (slow)");
    add_enum_option(ap, "--window", o.window, "SH ringing window for sh9");
    add_enum_option(ap, "--ao", o.ao, "AO baked per vertex, per pixel, or none");
    ap->add_option("--ao-rays", o.ao_rays, "AO rays per vertex or pixel")
        ->check(positive)
        ->capture_default_str();
    add_enum_option(ap, "--fresnel", o.fresnel, "Fresnel ratio");
    ap->add_option("--fresnel-power", o.fresnel_power, "Schlick's power")
        ->check(positive)
        ->capture_default_str();
    ap->add_option("--eta", eta, "n1 / n2 entering the glass (default: 1 / the material's IOR)")
        ->check(positive);
    ap->add_option("--etas", etas,
                   "One eta per channel, e.g. 0.65,0.67,0.69 (default: from the Abbe number)");
    ap->add_option("--spp", o.spp, "Samples per pixel")->check(positive)->capture_default_str();
    ap->add_option("--seed", o.seed, "Seed (the same camera rays as iblab render's)")
        ->check(seed_range)
        ->capture_default_str();
    add_enum_option(ap, "--eval", o.eval,
                    "Where the vectors and Fresnel are computed (vertex: interpolated, as a vertex shader)");
    add_enum_option(ap, "--lookup", o.lookup.filter,
                    "Environment lookups: bilinear, or over the pixel's footprint from mip-mapped maps "
                    "(trilinear, or anisotropic as a GPU's sampler)");
    ap->add_option("--max-anisotropy", o.lookup.max_anisotropy, "Most probes of an anisotropic lookup")
        ->check(positive)
        ->capture_default_str();
    ap->add_option("--lod-bias", o.lookup.lod_bias,
                   "Added to the mip level of filtered lookups, as a GPU's LOD bias (-0.79 matches the "
                   "mip chain's blur to the footprint)")
        ->check(above(-16, false))
        ->capture_default_str();
    add_enum_option(
        ap, "--secondary", o.secondary,
        "What reflected and refracted vectors read: the map at infinity, the glass object's own back "
        "faces then the map, or the scene traced one bounce (hybrid ray tracing)");
    ap->add_option("--max-glass-segments", o.max_glass_segments,
                   "Segments followed inside glass (--secondary object or scene), then the map")
        ->check(positive)
        ->capture_default_str();
    add_enum_option(
        ap, "--probes", o.probes.projection,
        "Local reflection probes of mirror, glossy and glass meshes (rendered by the path tracer at "
        "each one's centre, it left out), looked up plain, box- or sphere-projected onto the scene's "
        "bounds");
    ap->add_flag(
        "--traced-lights", o.traced_lights,
        "Lambertian surfaces: the map's dominant light cut out and the scene's punctual lights, each "
        "with a ray-traced shadow; the rest of the map through --irradiance");
    ap->add_flag("--diffuse-probes", o.probes.diffuse,
                 "Lambertian meshes: 9-term SH irradiance from a probe at their centre (it left out)");
    ap->add_option("--probe-size", o.probes.face_size, "Texels across a probe's cube face")
        ->check(positive)
        ->capture_default_str();
    ap->add_option("--probe-spp", o.probes.spp, "The path tracer's samples per probe texel")
        ->check(positive)
        ->capture_default_str();
    add_enum_option(ap, "--style", o.style, "Each material's trick of the lecture, or the toon shader");
    add_enum_option(ap, "--shading", o.shading,
                    "Lambertian surfaces: AO x irradiance, or plus Fresnel x reflection map");
    ap->add_option("--toon-ramps", ramps, "Toon ramps EDGE.png,DIFFUSE.png,SPECULAR.png (default: built in)");
    ap->add_option("--shininess", o.toon.shininess, "Toon specular exponent")
        ->check(positive)
        ->capture_default_str();
    ap->add_option("--width", options.scene.width, "Film width")->check(positive);
    ap->add_option("--height", options.scene.height, "Film height")->check(positive);
    ap->callback([ap] {
        iblab::approx_options& o = options.approx;
        const bool toon = o.style == iblab::shading_style::toon;
        for (const char* option : {"--irradiance", "--window", "--ao", "--ao-rays", "--fresnel",
                                   "--fresnel-power", "--eta", "--etas", "--eval", "--shading"})
            warn_unused(ap, option, toon,
                        "the toon shader (--style toon) uses only its ramps and --shininess");
        for (const char* option : {"--toon-ramps", "--shininess"})
            warn_unused(ap, option, !toon, "only the toon shader (--style toon) uses it");
        warn_unused(ap, "--window", !toon && o.irradiance != iblab::irradiance_source::sh9,
                    "only --irradiance sh9 is windowed");
        warn_unused(ap, "--fresnel-power", !toon && o.fresnel != iblab::fresnel_model::schlick,
                    "only --fresnel schlick has a power");
        warn_unused(ap, "--ao-rays", !toon && o.ao == iblab::ao_source::none, "--ao none casts no AO rays");
        warn_unused(ap, "--max-anisotropy", o.lookup.filter != iblab::lookup_filter::anisotropic,
                    "only --lookup anisotropic takes several probes");
        warn_unused(ap, "--lod-bias", o.lookup.filter == iblab::lookup_filter::bilinear,
                    "--lookup bilinear reads the full-size map alone");
        warn_unused(ap, "--max-glass-segments", o.secondary == iblab::secondary_rays::environment,
                    "--secondary environment follows no ray into the glass");
        for (const char* option : {"--probe-size", "--probe-spp"})
            warn_unused(ap, option, o.probes.projection == iblab::probe_projection::none && !o.probes.diffuse,
                        "no probe is asked for (--probes, --diffuse-probes)");
        warn_unused(ap, "--diffuse-probes", o.irradiance != iblab::irradiance_source::sh9,
                    "only --irradiance sh9 reads a probe's SH");
        warn_unused(ap, "--probes", o.secondary == iblab::secondary_rays::scene,
                    "--secondary scene traces the scene itself, and reads no probe");
        warn_unused(ap, "--eta", !toon && !etas.empty(), "--etas gives each channel's eta");
        if (eta > 0) o.eta = eta;
        if (!etas.empty()) o.etas = parse_etas(etas);
        if (!ramps.empty()) {
            std::vector<std::string> files = iblab::split_list(ramps);
            if (files.size() != 3)
                throw iblab::error("--toon-ramps", "expected three images: edge,diffuse,specular");
            o.toon.edge = iblab::load_ramp(files[0]);
            o.toon.diffuse = iblab::load_ramp(files[1]);
            o.toon.specular = iblab::load_ramp(files[2]);
        }
        iblab::approx_command(options);
    });
}

void add_fit_fresnel(CLI::App* fit) {
    static iblab::fit_fresnel_command_options options;
    iblab::fresnel_fit_options& o = options.fit;
    CLI::App* fresnel =
        fit->add_subcommand("fresnel", "Fit Schlick's eta and power to the exact Fresnel of an IOR");
    fresnel->add_option("--ior", o.ior, "Index of refraction of the glass (the other side: n = 1)")
        ->check(above(1, false))
        ->capture_default_str();
    fresnel->add_flag("--inside", o.inside,
                      "From the glass out: the transmitted angle, F = 1 under total internal reflection");
    fresnel
        ->add_option("--weight", options.weight,
                     "Measure over angles: cos (uniform in cos), angle (uniform in angle), or scene:CARD "
                     "(the histogram of cos at the card's glass pixels)")
        ->capture_default_str();
    fresnel->add_option("--samples", o.samples, "Quadrature points over the measure")
        ->check(positive)
        ->capture_default_str();
    fresnel->add_option("--bins", options.bins, "Bins over cos of the scene measure's histogram")
        ->check(positive)
        ->capture_default_str();
    fresnel->add_option("-o,--output", options.output, "Output .json; the plot goes beside it (.png)")
        ->capture_default_str();
    fresnel->callback([fresnel] {
        warn_unused(fresnel, "--bins", options.weight.rfind("scene:", 0) != 0,
                    "only the scene measure (--weight scene:CARD) has a histogram");
        iblab::fit_fresnel_command(options);
    });
}

void add_fit_image(CLI::App* fit) {
    static iblab::fit_image_command_options im;
    static std::string params = "eta,power";
    CLI::App* img = fit->add_subcommand(
        "image", "Fit the approximation's glass parameters so that iblab approx matches a ground truth");
    img->add_option("scene", im.scene.path, "Scene card (.json) or glTF (.gltf/.glb, with --env)")
        ->required();
    img->add_option("--env", im.scene.env_file, "Environment map (required with a glTF)");
    img->add_option("--reference", im.reference, "The ground truth's EXR, of the scene's film size")
        ->required();
    img->add_option("--params", params, "eta,power, etas,power (one eta per channel), eta or power")
        ->capture_default_str();
    img->add_option("--spp", im.fit.approx.spp,
                    "Approx samples per pixel (the ground truth's first camera rays)")
        ->check(positive)
        ->capture_default_str();
    img->add_option("--fresnel-power", im.fit.approx.fresnel_power, "Schlick's power to start from")
        ->check(positive)
        ->capture_default_str();
    add_enum_option(img, "--eval", im.fit.approx.eval,
                    "Where the vectors and Fresnel are computed (vertex: interpolated, as a vertex shader)");
    img->add_option("--width", im.scene.width, "Film width (overrides the card)")->check(positive);
    img->add_option("--height", im.scene.height, "Film height (overrides the card)")->check(positive);
    img->add_option("-o,--output", im.output, "Output .json; the plot goes beside it (.png)")
        ->capture_default_str();
    img->callback([] {
        im.fit.parameters = iblab::parse_image_fit_parameters(params);
        iblab::fit_image_command(im);
    });
}

void add_fit_ao_bounce(CLI::App* fit) {
    static iblab::fit_ao_bounce_options o;
    CLI::App* bounce = fit->add_subcommand(
        "ao-bounce", "Refit GTAO's multi-bounce AO cubic (Jimenez et al. 2016) to a scene's ground truth");
    bounce->add_option("scene", o.scene.path, "Scene card (.json) or glTF (.gltf/.glb, with --env)")
        ->required();
    bounce->add_option("--env", o.scene.env_file, "Environment map (required with a glTF)");
    bounce
        ->add_option("--reference", o.reference,
                     "The ground truth: iblab render (path) --aov ao,irradiance,albedo,material_id output")
        ->required();
    bounce->add_option("--width", o.scene.width, "Film width (as the reference was rendered)")
        ->check(positive);
    bounce->add_option("--height", o.scene.height, "Film height (as the reference was rendered)")
        ->check(positive);
    bounce->add_option("-o,--output", o.output, "Output .json")->capture_default_str();
    bounce->callback([] { iblab::fit_ao_bounce_command(o); });
}

void add_fit(CLI::App& app) {
    CLI::App* fit = app.add_subcommand("fit", "Least-squares fits of the approximations' parameters (Ceres)");
    fit->require_subcommand(1);
    add_fit_fresnel(fit);
    add_fit_image(fit);
    add_fit_ao_bounce(fit);
}

void add_compare(CLI::App& app) {
    static iblab::compare_command_options o;
    static float map_max = 0;
    CLI::App* cmp =
        app.add_subcommand("compare", "Error metrics and maps of an image against the ground truth");
    cmp->add_option("test", o.test,
                    "The approximation's image: EXR (linear), or an 8- or 16-bit PNG, JPEG or TIFF "
                    "(decoded to linear with its colour space, sRGB by default; LDR-FLIP)")
        ->required();
    cmp->add_option("reference", o.reference,
                    "The ground truth's image, EXR or LDR as the test (its id layers give the masks; an "
                    "EXR against an LDR test is tone-mapped as the PNG preview)")
        ->required();
    cmp->add_option("--ref-b", o.reference_b,
                    "A second, independent ground truth (another --seed): the reference's noise floor");
    cmp->add_option("-o,--output", o.output, "The report (.json)")->capture_default_str();
    cmp->add_option("--map", o.map, "Error map with a colour bar (.png)");
    add_enum_option(cmp, "--map-kind", o.map_kind, "What the error map shows");
    cmp->add_option("--map-max", map_max, "Top of the colour bar (default: the mask's 99th percentile)")
        ->check(positive);
    cmp->add_option("--colormap", o.colour_map, "inferno or magma")
        ->check(CLI::IsMember({"inferno", "magma"}))
        ->capture_default_str();
    cmp->add_option("--mask", o.mask,
                    "objects (all but the background), all, material:NAME|INDEX or mesh:NAME|INDEX")
        ->capture_default_str();
    cmp->callback([cmp] {
        for (const char* option : {"--map-kind", "--map-max", "--colormap"})
            warn_unused(cmp, option, o.map.empty(), "no error map is drawn without --map");
        if (map_max > 0) o.map_max = map_max;
        iblab::compare_command(o);
    });
}

void add_study(CLI::App& app) {
    static iblab::study_options o;
    static std::string budget = "flip=0.05", output;
    CLI::App* st = app.add_subcommand("study",
                                      "Every approximation of a scene against a cached ground truth: errors, "
                                      "costs, the cheapest within budget");
    st->add_option("cards", o.cards, "Scene cards (.json)")->required();
    st->add_option("--budget", budget, "Error budget: flip=X (HDR-FLIP mean), relmse=X or ssim=X")
        ->capture_default_str();
    CLI::Option* noise = st->add_option("--reference-noise", o.reference.noise_target,
                                        "Render the reference until its relative standard error is this")
                             ->check(positive)
                             ->capture_default_str();
    CLI::Option* time = st->add_option("--reference-time", o.reference.time_budget,
                                       "Render the reference for this many seconds")
                            ->check(positive)
                            ->excludes(noise);
    st->add_option("--references-from", o.reference.farm_plan,
                   "The path halves from this `iblab farm` plan folder (each card must be in the plan, "
                   "merged); the direct render and the ladder are rendered here")
        ->excludes(noise)
        ->excludes(time);
    st->add_option("--reference-max-seconds", o.reference.max_seconds,
                   "With --reference-noise: stop there even if the noise is not reached")
        ->check(positive)
        ->capture_default_str();
    st->add_option("--direct-spp", o.reference.direct_spp,
                   "Samples per pixel of each half of the direct render")
        ->check(positive)
        ->capture_default_str();
    st->add_flag("--fresh", o.reference.fresh, "Render the reference again even if it is cached");
    st->add_option("--cache", o.reference.cache_dir, "The reference cache (default: ~/.cache/iblab/study)");
    add_enum_option(st, "--sweeps", o.sweeps,
                    "The stability sweeps the scenes' materials call for, into the report: " +
                        enum_name_text<iblab::study_sweep_size>());
    st->add_option("--repeats", o.frame_repeats, "Frames timed per variant (the median is kept)")
        ->check(positive)
        ->capture_default_str();
    st->add_option("--width", o.width, "Film width (overrides the cards)")->check(positive);
    st->add_option("--height", o.height, "Film height (overrides the cards)")->check(positive);
    st->add_option("-o,--output", output, "Output folder: results.json, images/, charts/, report.html")
        ->required();
    st->callback([st] {
        warn_unused(st, "--reference-max-seconds",
                    st->count("--reference-time") + st->count("--references-from") > 0,
                    "only --reference-noise renders until a noise is reached");
        o.budget = iblab::parse_budget(budget);
        auto start = std::chrono::steady_clock::now();
        o.progress = [start](const std::string& line) {
            double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            fmt::print(stderr, "study [{:6.1f} s] {}\n", t, line);
        };
        iblab::study_command(o, output);
    });
}

void add_sweep(CLI::App& app) {
    static iblab::sweep_command_options o;
    CLI::App* sw = app.add_subcommand("sweep", "Stability sweeps: each method's error along what breaks it");
    sw->add_option("name", o.name, "The sweep: " + enum_name_text<iblab::sweep_kind>() + ", or all")
        ->required()
        ->check(CLI::IsMember([] {
            std::vector<std::string> names = enum_name_list<iblab::sweep_kind>();
            names.push_back("all");
            return names;
        }()));
    sw->add_flag("--quick", o.sweep.quick, "Reduced sizes (each sweep well under a minute on 2 cores)");
    sw->add_option("--env", o.sweep.env, "Environment map of the lit sweeps (default: a bundled map)");
    sw->add_option("-o,--output", o.output, "Output folder (with all: one folder per sweep in it)")
        ->required();
    sw->callback([] { iblab::sweep_command(o); });
}

// iblab farm plan|run|status: reference sets over a process pool here or a Slurm cluster
void add_farm(CLI::App& app) {
    static iblab::plan_options p;
    static int width = 0, height = 0;
    static iblab::farm_run_options r;
    static std::string status_plan;
    static bool status_json = false;
    CLI::App* farm =
        app.add_subcommand("farm", "Reference sets sharded by sample range, on a local pool or Slurm");
    farm->require_subcommand(1);
    CLI::App* plan = farm->add_subcommand("plan", "Write DIR/plan.json: every shard's and merge's command");
    plan->add_option("cards", p.cards, "Scene cards")->required();
    plan->add_option("--spp", p.spp, "Samples per pixel of each of the two halves (seeds 0 and 1)")
        ->required()
        ->check(positive);
    plan->add_option("--shards", p.shards, "Sample ranges per half")->required()->check(positive);
    plan->add_option("-o,--output", p.output_dir, "The farm's folder")->required();
    plan->add_option("--width", width, "Film width (overrides the cards)")->check(positive);
    plan->add_option("--height", height, "Film height (overrides the cards)")->check(positive);
    plan->add_option("--integrator", p.integrator, "path or direct")
        ->check(CLI::IsMember(enum_name_list<iblab::integrator_type>()));
    plan->add_option("--aov", p.aovs, "Extra layers of every render (as iblab render --aov)");
    plan->add_option("--iblab", p.iblab_binary, "The iblab executable the shards run (default: this one)");
    plan->callback([] {
        if (width > 0) p.width = width;
        if (height > 0) p.height = height;
        iblab::farm_plan_command(p);
    });
    CLI::App* run = farm->add_subcommand("run", "Run a plan (resumes: complete outputs are skipped)");
    run->add_option("plan", r.plan, "DIR/plan.json")->required();
    add_enum_option(run, "--engine", r.engine, "local (a process pool here) or slurm (sbatch job arrays)");
    run->add_option("--jobs", r.local.jobs, "local: worker processes (default: one per core)")
        ->check(positive);
    run->add_option("--partition", r.slurm.partition, "slurm: the partition");
    run->add_option("--time", r.slurm.time, "slurm: each job's time limit (sbatch --time)");
    run->add_option("--cpus-per-task", r.slurm.cpus_per_task, "slurm: CPUs of each shard")->check(positive);
    run->add_option("--sbatch-arg", r.slurm.sbatch_args, "slurm: another sbatch argument (repeatable)")
        ->allow_extra_args(false);
    run->callback([run] {
        const bool local = r.engine == iblab::farm_engine::local;
        warn_unused(run, "--jobs", !local, "the Slurm engine leaves the number of jobs to the cluster");
        for (const char* option : {"--partition", "--time", "--cpus-per-task", "--sbatch-arg"})
            warn_unused(run, option, local, "only the Slurm engine (--engine slurm) submits jobs");
        *command_status = iblab::farm_run_command(r);
    });
    CLI::App* status = farm->add_subcommand("status", "Done, running and failed shards; merged scenes");
    status->add_option("plan", status_plan, "DIR/plan.json")->required();
    status->add_flag("--json", status_json, "The status as JSON");
    status->callback([] { *command_status = iblab::farm_status_command(status_plan, status_json); });
}

}  // namespace

void add_commands(CLI::App& app, int& status) {
    command_status = &status;
    add_render(app);
    add_merge(app);
    add_irradiance(app);
    add_envconvert(app);
    add_bake_ao(app);
    add_approx(app);
    add_fit(app);
    add_compare(app);
    add_study(app);
    add_sweep(app);
    add_farm(app);
}

}  // namespace iblab::cli
