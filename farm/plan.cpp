#include "farm/plan.h"

#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "core/error.h"
#include "core/output_files.h"
#include "core/process.h"
#include "core/version.h"
#include "renderer/integrator.h"
#include "renderer/render.h"

namespace fs = std::filesystem;

namespace iblab {

namespace {

std::string absolute_path(const std::string& p) {
    std::error_code ec;
    fs::path a = fs::weakly_canonical(fs::absolute(p), ec);
    return ec ? fs::absolute(p).lexically_normal().string() : a.string();
}

// the card's stem, with anything but [A-Za-z0-9._-] replaced, unique in the plan
std::string scene_name(const std::string& card, std::set<std::string>& taken) {
    std::string stem = fs::path(card).stem().string(), name;
    for (char c : stem)
        name += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
    if (name.empty()) name = "scene";
    std::string unique = name;
    for (int i = 2; taken.count(unique); ++i) unique = fmt::format("{}-{}", name, i);
    taken.insert(unique);
    return unique;
}

std::vector<std::string> render_pass_through(const plan_options& o) {
    std::vector<std::string> args;
    if (o.width) args.insert(args.end(), {"--width", std::to_string(*o.width)});
    if (o.height) args.insert(args.end(), {"--height", std::to_string(*o.height)});
    if (!o.integrator.empty()) args.insert(args.end(), {"--integrator", o.integrator});
    if (!o.aovs.empty()) args.insert(args.end(), {"--aov", o.aovs});
    return args;
}

}  // namespace

std::pair<int, int> shard_sample_range(int n, int k, int i) {
    auto at = [&](int j) { return int(int64_t(j) * n / k); };
    return {at(i), at(i + 1)};
}

farm_plan make_plan(const plan_options& o) {
    if (o.cards.empty()) throw error("farm plan", "no scene cards given");
    if (o.spp < 1) throw error("--spp", fmt::format("must be at least 1, not {}", o.spp));
    if (o.shards < 1 || o.shards > o.spp)
        throw error("--shards", fmt::format("must be between 1 and --spp ({}), not {}", o.spp, o.shards));
    if (o.output_dir.empty()) throw error("farm plan", "no output folder (-o DIR)");
    if ((o.width && *o.width < 1) || (o.height && *o.height < 1))
        throw error("--width/--height", "must be positive");
    if (!o.integrator.empty() && o.integrator != to_string(integrator_type::path) &&
        o.integrator != to_string(integrator_type::direct))
        throw error("--integrator", fmt::format("must be path or direct, not '{}'", o.integrator));
    if (!o.aovs.empty()) parse_aovs(o.aovs);  // throws naming a wrong layer

    farm_plan plan;
    plan.dir = absolute_path(o.output_dir);
    plan.iblab_binary = o.iblab_binary.empty() ? this_executable() : absolute_path(o.iblab_binary);
    plan.spp = o.spp;
    plan.shards = o.shards;
    plan.render_options = nlohmann::json::object();
    if (o.width) plan.render_options["width"] = *o.width;
    if (o.height) plan.render_options["height"] = *o.height;
    if (!o.integrator.empty()) plan.render_options["integrator"] = o.integrator;
    if (!o.aovs.empty()) plan.render_options["aov"] = o.aovs;
    const std::vector<std::string> pass_through = render_pass_through(o);

    std::set<std::string> names, cards;
    for (const std::string& given : o.cards) {
        std::error_code ec;
        if (!fs::is_regular_file(given, ec)) throw error(given, "no such scene card");
        farm_scene scene;
        scene.card = absolute_path(given);
        if (!cards.insert(scene.card).second) throw error(given, "is given twice");
        scene.name = scene_name(scene.card, names);
        fs::path scene_dir = fs::path(plan.dir) / scene.name;
        for (uint64_t seed : reference_seeds) {
            farm_half half;
            half.seed = seed;
            std::string stem = fmt::format("seed{}", seed);
            half.output = (scene_dir / (stem + ".exr")).string();
            half.log = (scene_dir / (stem + ".merge.log")).string();
            half.merge_argv = {plan.iblab_binary, "merge"};
            for (int i = 0; i < o.shards; ++i) {
                farm_shard shard;
                shard.index = i;
                std::tie(shard.sample_begin, shard.sample_end) = shard_sample_range(o.spp, o.shards, i);
                fs::path base = scene_dir / stem / fmt::format("shard{:03}", i);
                shard.output = base.string() + ".exr";
                shard.log = base.string() + ".log";
                shard.argv = {plan.iblab_binary,
                              "render",
                              scene.card,
                              "--spp",
                              std::to_string(o.spp),
                              "--seed",
                              std::to_string(seed),
                              "--sample-range",
                              fmt::format("{}:{}", shard.sample_begin, shard.sample_end),
                              "-q",
                              "-o",
                              shard.output};
                shard.argv.insert(shard.argv.end(), pass_through.begin(), pass_through.end());
                half.merge_argv.push_back(shard.output);
                half.shards.push_back(std::move(shard));
            }
            half.merge_argv.insert(half.merge_argv.end(), {"-o", half.output});
            scene.halves.push_back(std::move(half));
        }
        plan.scenes.push_back(std::move(scene));
    }
    return plan;
}

nlohmann::json to_json(const farm_plan& plan) {
    nlohmann::json scenes = nlohmann::json::array();
    for (const farm_scene& s : plan.scenes) {
        nlohmann::json halves = nlohmann::json::array();
        for (const farm_half& h : s.halves) {
            nlohmann::json shards = nlohmann::json::array();
            for (const farm_shard& sh : h.shards)
                shards.push_back({{"index", sh.index},
                                  {"sample_range", {sh.sample_begin, sh.sample_end}},
                                  {"argv", sh.argv},
                                  {"output", sh.output},
                                  {"log", sh.log}});
            halves.push_back({{"seed", h.seed},
                              {"output", h.output},
                              {"merge", {{"argv", h.merge_argv}, {"log", h.log}}},
                              {"shards", shards}});
        }
        scenes.push_back({{"name", s.name}, {"card", s.card}, {"halves", halves}});
    }
    return {{"program", "iblab farm plan"},
            {"version", IBLAB_VERSION},
            {"dir", plan.dir},
            {"iblab", plan.iblab_binary},
            {"spp", plan.spp},
            {"shards", plan.shards},
            {"seeds", reference_seeds},
            {"halves_meaning",
             "the two halves of the study's reference: independent renders of --spp samples each, seeds 0 "
             "and 1"},
            {"render_options", plan.render_options},
            {"scenes", scenes}};
}

std::string plan_path(const std::string& dir_or_file) {
    std::error_code ec;
    if (fs::is_directory(dir_or_file, ec)) return (fs::path(dir_or_file) / "plan.json").string();
    return dir_or_file;
}

farm_plan read_plan(const std::string& given) {
    const std::string path = plan_path(given);
    std::ifstream in(path);
    if (!in) throw error(path, "cannot read the plan (write one with iblab farm plan)");
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded()) throw error(path, "is not valid JSON");
    if (!j.is_object() || j.value("program", "") != "iblab farm plan")
        throw error(path, "is not a plan of iblab farm plan");
    try {
        farm_plan plan;
        plan.dir = j.at("dir").get<std::string>();
        plan.iblab_binary = j.at("iblab").get<std::string>();
        plan.spp = j.at("spp").get<int>();
        plan.shards = j.at("shards").get<int>();
        plan.render_options = j.value("render_options", nlohmann::json::object());
        for (const auto& js : j.at("scenes")) {
            farm_scene s;
            s.name = js.at("name").get<std::string>();
            s.card = js.at("card").get<std::string>();
            for (const auto& jh : js.at("halves")) {
                farm_half h;
                h.seed = jh.at("seed").get<uint64_t>();
                h.output = jh.at("output").get<std::string>();
                h.merge_argv = jh.at("merge").at("argv").get<std::vector<std::string>>();
                h.log = jh.at("merge").at("log").get<std::string>();
                for (const auto& jsh : jh.at("shards")) {
                    farm_shard sh;
                    sh.index = jsh.at("index").get<int>();
                    sh.sample_begin = jsh.at("sample_range").at(0).get<int>();
                    sh.sample_end = jsh.at("sample_range").at(1).get<int>();
                    sh.argv = jsh.at("argv").get<std::vector<std::string>>();
                    sh.output = jsh.at("output").get<std::string>();
                    sh.log = jsh.at("log").get<std::string>();
                    if (sh.argv.empty()) throw error(path, "a shard has an empty command");
                    h.shards.push_back(std::move(sh));
                }
                if (h.merge_argv.empty()) throw error(path, "a merge has an empty command");
                s.halves.push_back(std::move(h));
            }
            plan.scenes.push_back(std::move(s));
        }
        return plan;
    } catch (const nlohmann::json::exception& e) {
        throw error(path, std::string("is not a complete plan: ") + e.what());
    }
}

void farm_plan_command(const plan_options& options) {
    farm_plan plan = make_plan(options);
    std::string path = (fs::path(plan.dir) / "plan.json").string();
    std::string text = to_json(plan).dump(2) + "\n";
    write_outputs({{path, [&](const std::string& p) { write_text(p, text); }}});
    fmt::print("wrote {}: {} scenes x 2 halves x {} shards ({} spp each half)\n", path, plan.scenes.size(),
               plan.shards, plan.spp);
}

}  // namespace iblab
