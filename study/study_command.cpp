// `iblab study ... -o DIR`: results.json and the images into a temporary folder beside DIR, the
// report script run on it (charts/, report.html), then the folder renamed to DIR: all or nothing.
#include <fmt/core.h>
#include <unistd.h>

#include <filesystem>

#include "compare/image_ops.h"
#include "core/error.h"
#include "core/output_files.h"
#include "core/python_script.h"
#include "renderer/render.h"
#include "renderer/render_command.h"
#include "study/study.h"

namespace iblab {

namespace {

namespace fs = std::filesystem;

constexpr const char* report_python = "/usr/bin/python3";  // the one with matplotlib

// The script lives in the source tree (IBLAB_SOURCE_DIR is a compile definition of this library).
std::string report_script() {
    return std::string(IBLAB_SOURCE_DIR) + "/study/study_report.py";
}

// Runs the report script on the folder; its stderr goes beside it and is removed after.
void run_report(const std::string& script, const std::string& folder) {
    const std::string stderr_file = folder + ".stderr";
    struct cleanup {
        std::string file;
        ~cleanup() {
            std::error_code ignored;
            fs::remove(file, ignored);
        }
    } remove_stderr{stderr_file};
    run_python_script(report_python, {script, folder}, stderr_file, "writing the report");
}

void write_images(const scene_study& s, const fs::path& folder) {
    fs::path dir = folder / "images" / s.name;
    fs::create_directories(dir);
    auto file = [&](const std::string& name) { return (dir / name).string(); };
    const study_reference& ref = s.reference;
    write_exr(file("reference.exr"), {{"", &ref.average},
                                      {"half_a", &ref.half_a},
                                      {"half_b", &ref.half_b},
                                      {"material_id", &ref.material_id},
                                      {"mesh_id", &ref.mesh_id}});
    write_png(file("reference.png"), preview_image(ref.average),
              "iblab study: the reference (average of the halves), clamped to [0, 1], sRGB");
    const direct_half &d = ref.direct, &da = ref.direct_a, &db = ref.direct_b;
    write_exr(file("direct.exr"), {{"", &d.beauty},
                                   {"half_a", &da.beauty},
                                   {"half_b", &db.beauty},
                                   {"ao", &d.ao},
                                   {"irradiance", &d.irradiance},
                                   {"visible_irradiance", &d.visible_irradiance},
                                   {"albedo", &d.albedo}});
    write_png(file("direct.png"), preview_image(d.beauty),
              "iblab study: the direct integrator, clamped to [0, 1], sRGB");
    pixel_mask objects = object_mask(ref.material_id);
    for (const variant_result& v : s.variants) {
        write_exr(file(v.spec.id + ".exr"), {{"", &v.beauty}, {"flip", &v.flip_map}});
        write_png(file(v.spec.id + ".png"), preview_image(v.beauty),
                  "iblab study: " + v.spec.label + ", clamped to [0, 1], sRGB");
        write_false_colour_png(file(v.spec.id + "_flip.png"), v.flip_map, objects, 0, 1, "inferno",
                               "HDR-FLIP against the reference, " + v.spec.label);
    }
}

}  // namespace

void study_command(const study_options& options, const std::string& output) {
    fs::path final_dir(output);
    if (fs::exists(final_dir) && !fs::is_directory(final_dir)) throw error(output, "is a file, not a folder");
    if (fs::is_directory(final_dir) && !fs::is_empty(final_dir) && !fs::exists(final_dir / "results.json"))
        throw error(output,
                    "is a folder with other files in it (no results.json of a study): not replacing it");
    study_result result = run_study(options);

    fs::path parent = fs::absolute(final_dir).parent_path();
    fs::create_directories(parent);
    fs::path temp = parent / fmt::format(".{}.tmp{}", final_dir.filename().string(), ::getpid());
    std::error_code ignored;
    fs::remove_all(temp, ignored);
    try {
        fs::create_directories(temp);
        for (const scene_study& s : result.scenes) write_images(s, temp);
        for (size_t i = 0; i < result.sweeps.size(); ++i) {
            const fs::path folder = temp / study_sweep_folder(result.sweeps, i);
            fs::create_directories(folder);
            write_sweep_charts(result.sweeps[i].result, folder.string());
        }
        write_text((temp / "results.json").string(), to_json(result).dump(2) + "\n");
        run_report(report_script(), temp.string());
        // the old study out of the way, the new one in, the old one removed
        fs::path old = parent / fmt::format(".{}.old{}", final_dir.filename().string(), ::getpid());
        bool replaced = fs::exists(final_dir);
        if (replaced) fs::rename(final_dir, old);
        fs::rename(temp, final_dir);
        if (replaced) fs::remove_all(old, ignored);
    } catch (...) {
        fs::remove_all(temp, ignored);
        throw;
    }
    fmt::print("wrote {}\n", (final_dir / "report.html").string());
    for (const scene_study& s : result.scenes)
        fmt::print("recommendation for {}: {}\n", s.name, s.advice.overall.sentence);
}

}  // namespace iblab
