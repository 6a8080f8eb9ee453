// `iblab sweep NAME|all`: runs the sweeps and writes their folders all or nothing. The charts
// are drawn by sweep/plot_sweep.py (run by /usr/bin/python3 with matplotlib) from the numbers
// computed here; the script computes nothing.
#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"
#include "core/output_files.h"
#include "core/python_script.h"
#include "core/version.h"
#include "fit/fresnel_plot.h"
#include "sweep/sweep.h"

namespace iblab {

namespace fs = std::filesystem;

void write_sweep_charts(const sweep_result& r, const std::string& folder) {
    const fs::path dir(folder);
    const std::string script = std::string(IBLAB_SOURCE_DIR) + "/sweep/plot_sweep.py";
    if (!fs::exists(script)) throw error(script, "the plot script is missing from the source tree");
    nlohmann::json j = to_json(r);
    const std::string data = (dir / ".charts.json").string(), err = (dir / ".plot.stderr").string();
    write_text(data, j.dump() + "\n");
    run_python_script(plot_python, {script, data, dir.string()}, err, "plotting");
    fs::remove(data);
    fs::remove(err);
    for (const sweep_chart& c : r.charts)
        for (const char* ext : {".svg", ".png"})
            if (!fs::exists(dir / (c.name + ext))) throw error(script, "wrote no " + c.name + ext);
}

namespace {

// results.json, summary.txt and the charts of one sweep into `dir` (a folder under the temporary one).
sweep_result write_sweep(const sweep_options& options, const fs::path& dir) {
    sweep_result r = run_sweep(options);
    if (r.non_finite != 0)
        throw error("sweep " + to_string(r.kind),
                    fmt::format("{} non-finite values in the results (a bug)", r.non_finite));
    fs::create_directories(dir);
    write_text((dir / "results.json").string(), to_json(r).dump(1) + "\n");
    write_text((dir / "summary.txt").string(), r.summary + "\n");
    write_sweep_charts(r, dir.string());
    return r;
}

}  // namespace

void sweep_command(const sweep_command_options& o) {
    if (o.output.empty()) throw error("-o", "an output folder is needed");
    std::vector<sweep_kind> kinds;
    if (o.name == "all") {
        for (size_t k = 0; k < sweep_kind_names.size(); ++k) kinds.push_back(sweep_kind(k));
    } else {
        kinds.push_back(parse_enum<sweep_kind>(o.name, "sweep"));
    }
    if (!o.sweep.env.empty()) {
        std::string lit;
        for (size_t k = 0; k < sweep_kind_names.size(); ++k)
            if (sweep_kind_lit[k]) lit += (lit.empty() ? "" : ", ") + std::string(sweep_kind_names[k]);
        if (std::none_of(kinds.begin(), kinds.end(), [](sweep_kind k) { return sweep_kind_lit[size_t(k)]; }))
            throw error("--env", fmt::format("the {} sweep uses no environment map (the lit sweeps: {})",
                                             o.name, lit));
        if (!fs::is_regular_file(o.sweep.env)) throw error("--env", o.sweep.env + ": no such file");
    }
    const fs::path out = fs::path(o.output).lexically_normal();
    const fs::path final_dir = out.has_filename() ? out : out.parent_path();
    if (!final_dir.parent_path().empty()) fs::create_directories(final_dir.parent_path());
    const fs::path temp = final_dir.string() + fmt::format(".partial-{}", getpid());
    std::error_code ignored;
    fs::remove_all(temp, ignored);
    try {
        nlohmann::json index = nlohmann::json::array();
        std::string summaries;
        for (sweep_kind kind : kinds) {
            sweep_options so = o.sweep;
            so.kind = kind;
            const fs::path dir = o.name == "all" ? temp / to_string(kind) : temp;
            sweep_result r = write_sweep(so, dir);
            index.push_back({{"sweep", to_string(kind)},
                             {"charts", r.charts.size()},
                             {"non_finite", r.non_finite},
                             {"seconds", r.seconds}});
            summaries += (o.name == "all" ? to_string(kind) + ": " : "") + r.summary + "\n";
            fmt::print("sweep {}: {} charts, {} non-finite values, {:.1f} s\n", to_string(kind),
                       r.charts.size(), r.non_finite, r.seconds);
        }
        if (o.name == "all") {
            write_text(
                (temp / "results.json").string(),
                nlohmann::json({{"sweeps", index}, {"quick", o.sweep.quick}, {"version", IBLAB_VERSION}})
                        .dump(1) +
                    "\n");
            write_text((temp / "summary.txt").string(), summaries);
        }
        // replace any earlier folder only now that everything is written
        if (fs::exists(final_dir)) {
            const fs::path old = final_dir.string() + fmt::format(".old-{}", getpid());
            fs::rename(final_dir, old);
            fs::rename(temp, final_dir);
            fs::remove_all(old, ignored);
        } else {
            fs::rename(temp, final_dir);
        }
    } catch (...) {
        fs::remove_all(temp, ignored);
        throw;
    }
    fmt::print("wrote {}\n", final_dir.string());
}

}  // namespace iblab
