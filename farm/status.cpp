#include "farm/status.h"

#include <fmt/core.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/process.h"
#include "farm/completion.h"
#include "farm/slurm_engine.h"

namespace fs = std::filesystem;

namespace iblab {

namespace {

bool local_process_alive(const std::string& log) {
    std::ifstream in(log + ".pid");
    long pid = 0;
    if (!(in >> pid) || pid <= 0) return false;
    return kill(pid_t(pid), 0) == 0 || errno == EPERM;
}

task_state from_slurm(const std::string& state) {
    if (state == "RUNNING" || state == "COMPLETING" || state == "CONFIGURING" || state == "STAGE_OUT")
        return task_state::running;
    if (state.find("DependencyNeverSatisfied") != std::string::npos) return task_state::blocked;
    return task_state::pending;  // PENDING, REQUEUED, SUSPENDED, REQUEUE_HOLD, ...
}

// the latest Slurm job of each task: "scene/seed/shard" (shard -1: the merge) -> "123_4" or "124"
std::map<std::string, std::string> submitted_jobs(const farm_plan& plan, bool& any) {
    std::map<std::string, std::string> jobs;
    std::ifstream in(slurm_jobs_path(plan));
    any = bool(in);
    if (!in) return jobs;
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (!j.is_object() || !j.contains("submissions")) return jobs;
    for (const auto& s : j["submissions"]) {
        std::string key = fmt::format("{}/{}/", s.value("scene", ""), s.value("seed", uint64_t(0)));
        std::string array = s.value("array_job", "");
        if (!array.empty())
            for (int t : s.value("tasks", std::vector<int>{}))
                jobs[key + std::to_string(t)] = fmt::format("{}_{}", array, t);
        if (std::string merge = s.value("merge_job", ""); !merge.empty()) jobs[key + "-1"] = merge;
    }
    return jobs;
}

}  // namespace

std::map<std::string, std::string> parse_squeue(const std::string& out) {
    std::map<std::string, std::string> states;
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
        size_t a = line.find('|');
        if (a == std::string::npos) continue;
        size_t b = line.find('|', a + 1);
        std::string id = line.substr(0, a);
        std::string state = line.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
        std::string reason = b == std::string::npos ? "" : line.substr(b + 1);
        while (!id.empty() && id.front() == ' ') id.erase(id.begin());
        if (reason == "DependencyNeverSatisfied") state += "/" + reason;
        states[id] = state;
    }
    return states;
}

namespace {

// every job and array task in the queue, one `id|state|reason` line each
process_result run_squeue() {
    return run_process({.argv = {"squeue", "--array", "--noheader", "--format=%i|%T|%r"},
                        .out = to_pipe(),
                        .err = to_parent()});
}

}  // namespace

std::vector<std::string> farm_jobs_in_queue(const farm_plan& plan) {
    bool any = false;
    std::map<std::string, std::string> jobs = submitted_jobs(plan, any);
    std::vector<std::string> queued;
    if (!any || !program_available("squeue")) return queued;
    process_result r = run_squeue();
    if (r.status != 0) return queued;
    std::map<std::string, std::string> queue = parse_squeue(r.out);
    for (const auto& [task, job] : jobs)
        if (queue.count(job)) queued.push_back(job);
    return queued;
}

farm_status run_status(const farm_plan& plan) {
    farm_status status;
    bool slurm_used = false;
    std::map<std::string, std::string> jobs = submitted_jobs(plan, slurm_used);
    std::map<std::string, std::string> queue;
    bool queue_known = false;
    if (!slurm_used) {
        status.slurm = "not used";
    } else if (!program_available("squeue")) {
        status.slurm = "squeue is not on PATH: the Slurm jobs' states are unknown";
    } else {
        process_result r = run_squeue();
        if (r.status != 0) {
            status.slurm =
                fmt::format("squeue failed (exit status {}): the Slurm jobs' states are unknown", r.status);
        } else {
            status.slurm = "squeue";
            queue = parse_squeue(r.out);
            queue_known = true;
        }
    }
    auto state_of = [&](const std::string& key, const std::string& log, const std::string& incomplete) {
        if (incomplete.empty()) return task_state::done;
        if (local_process_alive(log)) return task_state::running;
        if (auto job = jobs.find(key); job != jobs.end()) {
            if (!queue_known) return task_state::unknown;
            if (auto q = queue.find(job->second); q != queue.end()) return from_slurm(q->second);
        }
        std::error_code ec;
        return fs::exists(log, ec) ? task_state::failed : task_state::not_started;
    };
    for (const farm_scene& scene : plan.scenes) {
        scene_status ss;
        ss.name = scene.name;
        for (const farm_half& half : scene.halves) {
            half_status hs;
            hs.seed = half.seed;
            hs.merged = half.output;
            std::string key = fmt::format("{}/{}/", scene.name, half.seed);
            for (const farm_shard& sh : half.shards)
                hs.shards.push_back(state_of(key + std::to_string(sh.index), sh.log,
                                             shard_incomplete_reason(plan, half, sh)));
            hs.merge = state_of(key + "-1", half.log, merge_incomplete_reason(plan, half));
            ss.halves.push_back(std::move(hs));
        }
        status.scenes.push_back(std::move(ss));
    }
    return status;
}

nlohmann::json to_json(const farm_status& status) {
    nlohmann::json scenes = nlohmann::json::array();
    for (const scene_status& s : status.scenes) {
        nlohmann::json halves = nlohmann::json::array();
        bool merged = !s.halves.empty();
        for (const half_status& h : s.halves) {
            nlohmann::json shards = nlohmann::json::array();
            for (task_state t : h.shards) shards.push_back(to_string(t));
            halves.push_back(
                {{"seed", h.seed}, {"shards", shards}, {"merge", to_string(h.merge)}, {"output", h.merged}});
            merged = merged && h.merge == task_state::done;
        }
        scenes.push_back({{"name", s.name}, {"merged", merged}, {"halves", halves}});
    }
    return {{"program", "iblab farm status"}, {"slurm", status.slurm}, {"scenes", scenes}};
}

std::string status_table(const farm_status& status) {
    size_t width = 5;
    for (const scene_status& s : status.scenes) width = std::max(width, s.name.size());
    std::string out;
    std::map<task_state, int> all;
    int merged_scenes = 0, shards = 0;
    for (const scene_status& s : status.scenes) {
        std::map<task_state, int> count;
        int total = 0;
        bool merged = !s.halves.empty();
        std::string merges;
        for (const half_status& h : s.halves) {
            for (task_state t : h.shards) count[t]++, all[t]++, total++;
            merges += fmt::format("  seed {} merge: {}", h.seed, to_string(h.merge));
            merged = merged && h.merge == task_state::done;
        }
        shards += total;
        merged_scenes += merged;
        std::string counts;
        for (task_state t : {task_state::running, task_state::pending, task_state::blocked,
                             task_state::failed, task_state::not_started, task_state::unknown})
            if (count[t] > 0) counts += fmt::format(", {} {}", count[t], to_string(t));
        out += fmt::format("{:<{}}  {}  shards {}/{} done{}{}\n", s.name, width,
                           merged ? "merged " : "not yet", count[task_state::done], total, counts, merges);
    }
    out += fmt::format(
        "{} of {} scenes merged; shards: {} of {} done, {} running, {} pending, {} failed (Slurm: {})\n",
        merged_scenes, status.scenes.size(), all[task_state::done], shards, all[task_state::running],
        all[task_state::pending], all[task_state::failed], status.slurm);
    return out;
}

}  // namespace iblab
