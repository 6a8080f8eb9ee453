#include "farm/local_engine.h"

#include <fmt/core.h>
#include <unistd.h>

#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/error.h"
#include "core/process.h"
#include "core/stopwatch.h"
#include "farm/completion.h"

namespace fs = std::filesystem;

namespace iblab {

namespace {

struct task {
    size_t scene = 0, half = 0;
    int shard = -1;  // -1: the half's merge
    int attempts = 0;
};

struct running_task {
    task t;
    pid_t pid = 0;
};

struct half_progress {
    int shards_left = 0;
    bool failed = false;
};

void append_line(const std::string& path, const std::string& line) {
    std::ofstream out(path, std::ios::app);
    out << line << "\n";
}

}  // namespace

std::string file_tail(const std::string& path, int lines) {
    std::ifstream in(path);
    std::deque<std::string> last;
    for (std::string line; std::getline(in, line);) {
        last.push_back(line);
        if (int(last.size()) > lines) last.pop_front();
    }
    std::string out;
    for (const std::string& l : last) out += l + "\n";
    return out;
}

local_run_result run_local(const farm_plan& plan, const local_run_options& options) {
    auto started = stopwatch_clock::now();
    const int jobs = options.jobs > 0 ? options.jobs : std::max(1, int(std::thread::hardware_concurrency()));
    local_run_result result;
    std::vector<std::vector<half_progress>> progress(plan.scenes.size());
    std::deque<task> queue;
    for (size_t s = 0; s < plan.scenes.size(); ++s) {
        const farm_scene& scene = plan.scenes[s];
        progress[s].resize(scene.halves.size());
        for (size_t h = 0; h < scene.halves.size(); ++h) {
            const farm_half& half = scene.halves[h];
            if (merge_complete(plan, half)) {
                result.merges_skipped++;
                result.shards_skipped += int(half.shards.size());
                continue;
            }
            for (const farm_shard& shard : half.shards) {
                if (shard_complete(plan, half, shard)) {
                    result.shards_skipped++;
                } else {
                    queue.push_back({s, h, shard.index});
                    progress[s][h].shards_left++;
                }
            }
            if (progress[s][h].shards_left == 0) queue.push_back({s, h, -1});
        }
    }

    auto name_of = [&](const task& t) {
        const farm_scene& scene = plan.scenes[t.scene];
        return t.shard < 0
                   ? fmt::format("{} seed {} merge", scene.name, scene.halves[t.half].seed)
                   : fmt::format("{} seed {} shard {}", scene.name, scene.halves[t.half].seed, t.shard);
    };
    auto argv_of = [&](const task& t) -> const std::vector<std::string>& {
        const farm_half& half = plan.scenes[t.scene].halves[t.half];
        return t.shard < 0 ? half.merge_argv : half.shards[size_t(t.shard)].argv;
    };
    auto log_of = [&](const task& t) -> const std::string& {
        const farm_half& half = plan.scenes[t.scene].halves[t.half];
        return t.shard < 0 ? half.log : half.shards[size_t(t.shard)].log;
    };
    auto report = [&](const std::string& line) {
        if (options.report) options.report(line);
    };

    std::vector<running_task> running;
    auto start = [&](task t) {
        t.attempts++;
        const std::string& log = log_of(t);
        fs::create_directories(fs::path(log).parent_path());
        append_line(log, fmt::format("== iblab farm (local engine): {}, attempt {}: {}", name_of(t),
                                     t.attempts, shell_command_line(argv_of(t))));
        pid_t pid = 0;
        try {
            pid = start_process({.argv = argv_of(t), .out = appended_to(log), .err = to_stdout()});
        } catch (const error& e) {
            append_line(log, fmt::format("iblab farm: {}", e.what()));
            return std::optional<running_task>{};
        }
        append_line(log + ".pid", std::to_string(pid));
        return std::optional<running_task>{running_task{t, pid}};
    };

    // what happens after a task ends (status: its exit status)
    auto finished = [&](const task& t, int status) {
        const std::string& log = log_of(t);
        append_line(log, fmt::format("== iblab farm: exit status {}", status));
        std::error_code ec;
        fs::remove(log + ".pid", ec);
        const farm_half& half = plan.scenes[t.scene].halves[t.half];
        half_progress& hp = progress[t.scene][t.half];
        std::string why = t.shard < 0 ? merge_incomplete_reason(plan, half)
                                      : shard_incomplete_reason(plan, half, half.shards[size_t(t.shard)]);
        if (status == 0 && why.empty()) {
            (t.shard < 0 ? result.merges_run : result.shards_run)++;
            report(fmt::format("done    {}", name_of(t)));
            if (t.shard >= 0 && --hp.shards_left == 0 && !hp.failed) queue.push_front({t.scene, t.half, -1});
            return;
        }
        if (status == 0) append_line(log, fmt::format("iblab farm: exited 0 but {}", why));
        if (t.attempts < 2) {
            result.retries++;
            report(fmt::format("retry   {} (exit status {}; log {})", name_of(t), status, log));
            queue.push_back(t);
            return;
        }
        hp.failed = true;
        report(fmt::format("FAILED  {} (exit status {}; log {})", name_of(t), status, log));
        result.failures.push_back({name_of(t), log, status, status == 0 ? why : "", file_tail(log, 8)});
    };

    while (!queue.empty() || !running.empty()) {
        while (int(running.size()) < jobs && !queue.empty()) {
            task t = queue.front();
            queue.pop_front();
            if (std::optional<running_task> r = start(t))
                running.push_back(*r);
            else
                finished({t.scene, t.half, t.shard, t.attempts + 1}, 127);
        }
        bool reaped = false;
        for (size_t i = 0; i < running.size();) {
            if (std::optional<int> status = exit_status_if_ended(running[i].pid)) {
                task t = running[i].t;
                running.erase(running.begin() + long(i));
                finished(t, *status);
                reaped = true;
            } else {
                ++i;
            }
        }
        if (!reaped && !running.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    result.seconds = seconds_since(started);
    return result;
}

nlohmann::json to_json(const local_run_result& r) {
    nlohmann::json failures = nlohmann::json::array();
    for (const farm_failure& f : r.failures)
        failures.push_back({{"task", f.task},
                            {"log", f.log},
                            {"status", f.status},
                            {"reason", f.reason},
                            {"log_tail", f.log_tail}});
    return {{"engine", "local"},
            {"shards_run", r.shards_run},
            {"shards_skipped", r.shards_skipped},
            {"merges_run", r.merges_run},
            {"merges_skipped", r.merges_skipped},
            {"retries", r.retries},
            {"failures", failures},
            {"seconds", r.seconds}};
}

}  // namespace iblab
