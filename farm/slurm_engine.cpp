#include "farm/slurm_engine.h"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/output_files.h"
#include "core/process.h"
#include "farm/completion.h"
#include "farm/status.h"

namespace fs = std::filesystem;

namespace iblab {

namespace {

std::string script_stem(const farm_plan& plan, const farm_scene& scene, const farm_half& half) {
    return (fs::path(plan.dir) / "slurm" / fmt::format("{}-seed{}", scene.name, half.seed)).string();
}

std::string job_name(const farm_scene& scene, const farm_half& half, const char* what) {
    return fmt::format("iblab-{}-seed{}-{}", scene.name, half.seed, what);
}

const char* script_header =
    "#!/bin/bash\n"
    "# Written by iblab farm run --engine slurm from the plan {plan}.\n"
    "# {what}\n"
    "set -u\n";

std::string sbatch_job_id(const std::string& out) {
    std::string id = out.substr(0, out.find_first_of(";\n\r "));
    if (id.empty() || !std::all_of(id.begin(), id.end(), ::isdigit)) return "";
    return id;
}

std::vector<std::string> common_sbatch_args(const slurm_options& o) {
    std::vector<std::string> args;
    if (!o.partition.empty()) args.push_back("--partition=" + o.partition);
    if (!o.time.empty()) args.push_back("--time=" + o.time);
    if (o.cpus_per_task > 0) args.push_back(fmt::format("--cpus-per-task={}", o.cpus_per_task));
    args.insert(args.end(), o.sbatch_args.begin(), o.sbatch_args.end());
    return args;
}

std::string submit(const std::vector<std::string>& argv) {
    process_result r = run_process({.argv = argv, .out = to_pipe(), .err = to_parent()});
    std::string id = sbatch_job_id(r.out);
    if (r.status != 0 || id.empty())
        throw error("sbatch", fmt::format("{} (exit status {}{}{})", shell_command_line(argv), r.status,
                                          r.out.empty() ? "" : "; it printed: ", r.out));
    return id;
}

void append_jobs(const farm_plan& plan, const slurm_submission& s) {
    std::string path = slurm_jobs_path(plan);
    nlohmann::json jobs = {{"submissions", nlohmann::json::array()}};
    if (std::ifstream in(path); in) {
        nlohmann::json old = nlohmann::json::parse(in, nullptr, false);
        if (old.is_object() && old.contains("submissions") && old["submissions"].is_array()) jobs = old;
    }
    slurm_run_result one;
    one.submitted.push_back(s);
    jobs["submissions"].push_back(to_json(one)["submitted"][0]);
    std::string text = jobs.dump(2) + "\n";
    write_outputs({{path, [&](const std::string& p) { write_text(p, text); }}});
}

}  // namespace

std::string slurm_jobs_path(const farm_plan& plan) {
    return (fs::path(plan.dir) / "slurm" / "jobs.json").string();
}

std::string slurm_array_list(const std::vector<int>& given) {
    std::vector<int> v = given;
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    std::string out;
    for (size_t i = 0; i < v.size();) {
        size_t j = i;
        while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
        if (!out.empty()) out += ',';
        out += j == i ? std::to_string(v[i]) : fmt::format("{}-{}", v[i], v[j]);
        i = j + 1;
    }
    return out;
}

std::string slurm_shards_script(const farm_plan& plan, const farm_scene& scene, const farm_half& half) {
    std::string s = fmt::format(
        fmt::runtime(script_header), fmt::arg("plan", (fs::path(plan.dir) / "plan.json").string()),
        fmt::arg("what", fmt::format("Scene {}, seed {}: array task i renders shard i of {}.", scene.name,
                                     half.seed, half.shards.size())));
    s += "case \"${SLURM_ARRAY_TASK_ID:?this script is a Slurm array job}\" in\n";
    for (const farm_shard& sh : half.shards)
        s += fmt::format("  {}) log={}; command=({}) ;;\n", sh.index, shell_quoted(sh.log),
                         shell_command_line(sh.argv));
    s += "  *) echo \"iblab farm: no shard $SLURM_ARRAY_TASK_ID in this script\" >&2; exit 2 ;;\n";
    s += "esac\n";
    s += "mkdir -p \"$(dirname \"$log\")\"\n";
    s += "echo \"== iblab farm (slurm engine): job ${SLURM_JOB_ID} = "
         "${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}, "
         "restart ${SLURM_RESTART_COUNT:-0}, on $(hostname): ${command[*]}\" >> \"$log\"\n";
    s += "exec \"${command[@]}\" >> \"$log\" 2>&1\n";
    return s;
}

std::string slurm_merge_script(const farm_plan& plan, const farm_scene& scene, const farm_half& half) {
    std::string s = fmt::format(fmt::runtime(script_header),
                                fmt::arg("plan", (fs::path(plan.dir) / "plan.json").string()),
                                fmt::arg("what", fmt::format("Scene {}, seed {}: the merge of its {} shards.",
                                                             scene.name, half.seed, half.shards.size())));
    s += fmt::format("log={}\ncommand=({})\n", shell_quoted(half.log), shell_command_line(half.merge_argv));
    s += "mkdir -p \"$(dirname \"$log\")\"\n";
    s += "echo \"== iblab farm (slurm engine): job ${SLURM_JOB_ID}, restart ${SLURM_RESTART_COUNT:-0}, on "
         "$(hostname): ${command[*]}\" >> \"$log\"\n";
    s += "exec \"${command[@]}\" >> \"$log\" 2>&1\n";
    return s;
}

slurm_run_result run_slurm(const farm_plan& plan, const slurm_options& options) {
    if (!program_available("sbatch")) throw error("sbatch", "is not on PATH (is this a Slurm login node?)");
    // a second submission while the first one's jobs are queued would render the shards twice
    if (std::vector<std::string> queued = farm_jobs_in_queue(plan); !queued.empty())
        throw error(
            slurm_jobs_path(plan),
            fmt::format("{} jobs of an earlier submission are still queued or running (e.g. {}): wait "
                        "for them (iblab farm status) or scancel them, then run again",
                        queued.size(), queued.front()));
    slurm_run_result result;
    const std::vector<std::string> common = common_sbatch_args(options);
    for (const farm_scene& scene : plan.scenes)
        for (const farm_half& half : scene.halves) {
            if (merge_complete(plan, half)) {
                result.halves_done++;
                continue;
            }
            slurm_submission sub;
            sub.scene = scene.name;
            sub.seed = half.seed;
            std::string stem = script_stem(plan, scene, half);
            sub.shards_script = stem + ".shards.sh";
            sub.merge_script = stem + ".merge.sh";
            for (const farm_shard& sh : half.shards)
                if (!shard_complete(plan, half, sh)) sub.tasks.push_back(sh.index);
            std::string shards_text = slurm_shards_script(plan, scene, half);
            std::string merge_text = slurm_merge_script(plan, scene, half);
            write_outputs({{sub.shards_script, [&](const std::string& p) { write_text(p, shards_text); }},
                           {sub.merge_script, [&](const std::string& p) { write_text(p, merge_text); }}});
            fs::permissions(sub.shards_script, fs::perms::owner_exec | fs::perms::group_exec,
                            fs::perm_options::add);
            fs::permissions(sub.merge_script, fs::perms::owner_exec | fs::perms::group_exec,
                            fs::perm_options::add);
            std::vector<std::string> merge = {"sbatch", "--parsable",
                                              "--job-name=" + job_name(scene, half, "merge"),
                                              "--output=" + stem + "-merge-%j.out"};
            if (!sub.tasks.empty()) {
                std::vector<std::string> array = {"sbatch",
                                                  "--parsable",
                                                  "--array=" + slurm_array_list(sub.tasks),
                                                  "--requeue",
                                                  "--job-name=" + job_name(scene, half, "shards"),
                                                  "--output=" + stem + "-shard-%A_%a.out"};
                array.insert(array.end(), common.begin(), common.end());
                array.push_back(sub.shards_script);
                sub.sbatch_commands.push_back(array);
                sub.array_job = submit(array);
                merge.push_back("--dependency=afterok:" + sub.array_job);
            }
            merge.insert(merge.end(), common.begin(), common.end());
            merge.push_back(sub.merge_script);
            sub.sbatch_commands.push_back(merge);
            try {
                sub.merge_job = submit(merge);
            } catch (...) {
                append_jobs(plan, sub);
                throw;
            }
            append_jobs(plan, sub);
            result.submitted.push_back(std::move(sub));
        }
    return result;
}

nlohmann::json to_json(const slurm_run_result& r) {
    nlohmann::json subs = nlohmann::json::array();
    for (const slurm_submission& s : r.submitted)
        subs.push_back({{"scene", s.scene},
                        {"seed", s.seed},
                        {"tasks", s.tasks},
                        {"array_job", s.array_job},
                        {"merge_job", s.merge_job},
                        {"shards_script", s.shards_script},
                        {"merge_script", s.merge_script},
                        {"sbatch_commands", s.sbatch_commands}});
    return {{"engine", "slurm"}, {"submitted", subs}, {"halves_done", r.halves_done}};
}

}  // namespace iblab
