// study/study_report.py: results.json (STUDY_SCHEMA.md) into charts and one self-contained
// report.html, which must load in headless Chromium with every image and no script error.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/image.h"
#include "core/process.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

namespace fs = std::filesystem;
using testing::temp_dir;

const std::string python = "/usr/bin/python3";
const std::string chromium = "/usr/bin/chromium";

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_text_file(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
}

// Every image path under an "images" object of the results, with the film size of its scene.
void collect_images(const nlohmann::json& j, std::vector<std::string>& paths) {
    if (j.is_object()) {
        for (auto& [key, value] : j.items()) {
            if (key == "images" && value.is_object()) {
                for (auto& [_, path] : value.items()) paths.push_back(path.get<std::string>());
            } else {
                collect_images(value, paths);
            }
        }
    } else if (j.is_array()) {
        for (const auto& value : j) collect_images(value, paths);
    }
}

// The committed fixture (tests/data/study/results.json) and real PNGs for every image it names,
// written by the project's own image code: a different gradient each, so a mixed-up image shows.
nlohmann::json write_fixture(const temp_dir& dir) {
    nlohmann::json results =
        nlohmann::json::parse(read_text(std::string(IBLAB_TEST_DATA) + "/study/results.json"));
    for (const auto& s : results["scenes"]) {
        std::vector<std::string> paths;
        collect_images(s, paths);
        int w = s["film"]["width"], h = s["film"]["height"];
        for (size_t k = 0; k < paths.size(); ++k) {
            image img(w, h, 3);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    img.at(x, y, 0) = std::fmod(float(x) / float(w) + 0.13f * float(k), 1.0f);
                    img.at(x, y, 1) = float(y) / float(h);
                    img.at(x, y, 2) = 0.3f + 0.1f * float(k % 5);
                }
            fs::path p = dir.path / paths[k];
            fs::create_directories(p.parent_path());
            write_png(p.string(), img, "test image");
        }
    }
    // the sweeps' charts, a gradient each
    std::vector<std::string> charts;
    collect_images(results["sweeps"], charts);
    for (size_t k = 0; k < charts.size(); ++k) {
        image img(80, 50, 3);
        for (int y = 0; y < 50; ++y)
            for (int x = 0; x < 80; ++x) img.at(x, y, k % 3) = float(x + y) / 130.0f;
        fs::path p = dir.path / charts[k];
        fs::create_directories(p.parent_path());
        write_png(p.string(), img, "test chart");
    }
    write_text_file(dir.file("results.json"), results.dump(1));
    return results;
}

struct script_run {
    int status;
    std::string err;
};

script_run run_report(const temp_dir& dir) {
    std::string script = std::string(IBLAB_SOURCE_DIR) + "/study/study_report.py";
    std::string err_file = dir.file("report_stderr.txt");
    int status =
        run_process({.argv = {python, script, dir.path.string()}, .out = to_null(), .err = to_file(err_file)})
            .status;
    return {status, read_text(err_file)};
}

// Runs chromium in its own process group, so that the whole of it is stopped when it ends or
// times out, stdout into `out` and stderr into `out`.stderr. Returns the exit status, or -1 on the
// timeout.
int run_chromium(const std::vector<std::string>& args, const std::string& out, std::chrono::seconds timeout) {
    std::vector<std::string> argv{chromium};
    argv.insert(argv.end(), args.begin(), args.end());
    process_result r = run_process({.argv = argv,
                                    .out = to_file(out),
                                    .err = to_file(out + ".stderr"),
                                    .timeout_seconds = double(timeout.count()),
                                    .own_group = true});
    return r.timed_out ? -1 : r.status;
}

std::vector<std::string> chromium_flags(const temp_dir& dir, const std::string& profile) {
    fs::create_directories(dir.path / profile);
    return {"--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
            "--user-data-dir=" + (dir.path / profile).string()};
}

TEST(study_report, writes_the_charts_and_one_self_contained_page) {
    temp_dir dir;
    nlohmann::json results = write_fixture(dir);
    script_run run = run_report(dir);
    ASSERT_EQ(run.status, 0) << run.err;

    for (const auto& s : results["scenes"]) {
        std::string name = s["name"];
        for (std::string chart : {"frame_error", "precompute_error", "convergence"})
            for (std::string ext : {".svg", ".png"}) {
                fs::path p = dir.path / "charts" / (name + "_" + chart + ext);
                EXPECT_TRUE(fs::exists(p) && fs::file_size(p) > 1000) << p;
            }
    }
    // only the scene with a decomposition gets its bars
    EXPECT_TRUE(fs::exists(dir.path / "charts/tiny_decomposition.svg"));
    EXPECT_FALSE(fs::exists(dir.path / "charts/glass_decomposition.svg"));

    std::string page = read_text(dir.file("report.html"));
    ASSERT_FALSE(page.empty());
    // self-contained: every image inlined, nothing fetched
    // (plain finds: std::regex recurses per character and overflows the stack on a data: URI)
    size_t images = 0;
    for (size_t at = page.find("<img"); at != std::string::npos; at = page.find("<img", at + 1)) {
        size_t end = page.find('>', at);
        std::string tag = page.substr(at, std::min<size_t>(end - at, 400));
        size_t src = tag.find(" src=\"");
        if (src == std::string::npos) continue;  // the slider's images, filled by the page's script
        EXPECT_EQ(tag.compare(src + 6, 11, "data:image/"), 0) << tag.substr(0, 120);
        ++images;
    }
    // per scene: the charts, the reference (and direct), every variant's image and error map;
    // the sweeps' charts
    EXPECT_GE(images, size_t(4 + 2 + 5 * 2 + 3 + 1 + 2 * 2 + 2 * 2));
    for (std::string external : {"http://", "https://", "<link", "@import", "src=\"//"})
        EXPECT_EQ(page.find(external), std::string::npos) << external;
    // what a reader comes for, in the order the page promises: the recommendation first
    size_t recommendation = page.find("Use: 9-term SH (hann), AO per vertex at 64 rays");
    ASSERT_NE(recommendation, std::string::npos);
    EXPECT_LT(recommendation, page.find("Speed against accuracy"));
    EXPECT_NE(page.find("Nothing meets the budget"), std::string::npos);  // the glass scene
    EXPECT_NE(page.find("Exact Fresnel, three etas comes closest"),
              std::string::npos);                                                  // and what comes closest
    EXPECT_NE(page.find("the reference is too noisy to say"), std::string::npos);  // a null's note
    EXPECT_NE(page.find("from the cache"), std::string::npos);
    EXPECT_NE(page.find("AMD EPYC 7B13"), std::string::npos);
    EXPECT_NE(page.find("<h2>Summary</h2>"), std::string::npos);  // two scenes: a summary table
    EXPECT_NE(page.find("-5.00e-04"), std::string::npos);         // the negative rest, as it is
    // the sweeps: after the scenes, each scene pointing at those its materials call for
    size_t sweeps = page.find("<h2>Stability sweeps");
    ASSERT_NE(sweeps, std::string::npos);
    EXPECT_GT(sweeps, page.find("id=\"scene-glass\""));
    EXPECT_NE(page.find("<a href=\"#sweep-fresnel\">fresnel</a>"), std::string::npos);
    EXPECT_NE(page.find("id=\"sweep-sh-ringing-sunrise\""), std::string::npos);
    const std::string summary = results["sweeps"][0]["summary"];
    EXPECT_NE(page.find(summary.substr(0, 60)), std::string::npos);
}

TEST(study_report, loads_in_headless_chromium_with_every_image_and_no_script_error) {
    if (!fs::exists(chromium))
        GTEST_SKIP() << chromium << " is not installed (make test installs the Debian package chromium)";
    temp_dir dir;
    write_fixture(dir);
    script_run run = run_report(dir);
    ASSERT_EQ(run.status, 0) << run.err;
    const std::string page_url = "file://" + fs::absolute(dir.path / "report.html").string();
    // #check-sort: the page's check also clicks a header and checks the order
    const std::string url = page_url + "#check-sort";

    // the page's own script sets data-selfcheck to "ok" once every <img> is complete with a width,
    // window.onerror has seen nothing and the sorting works, or to "fail: why"
    std::vector<std::string> dump = chromium_flags(dir, "profile_dump");
    dump.insert(dump.end(), {"--virtual-time-budget=10000", "--dump-dom", url});
    int status = run_chromium(dump, dir.file("dom.html"), std::chrono::seconds(180));
    ASSERT_EQ(status, 0) << read_text(dir.file("dom.html.stderr"));
    std::string dom = read_text(dir.file("dom.html"));
    size_t check = dom.find("data-selfcheck=\"");
    ASSERT_NE(check, std::string::npos) << "the page's check never ran (a script error before it?)";
    check += 16;
    EXPECT_EQ(dom.substr(check, dom.find('"', check) - check), "ok");

    // the check can fail: the same page with one image's data cut short
    std::string page = read_text(dir.file("report.html"));
    size_t uri = page.find("data:image/png;base64,");
    ASSERT_NE(uri, std::string::npos);
    page.replace(uri + 22, 64, "AAAA");
    write_text_file(dir.file("broken.html"), page);
    std::vector<std::string> broken = chromium_flags(dir, "profile_broken");
    broken.insert(broken.end(), {"--virtual-time-budget=10000", "--dump-dom",
                                 "file://" + fs::absolute(dir.path / "broken.html").string()});
    ASSERT_EQ(run_chromium(broken, dir.file("broken_dom.html"), std::chrono::seconds(180)), 0);
    EXPECT_NE(read_text(dir.file("broken_dom.html")).find("data-selfcheck=\"fail: "), std::string::npos);

    // and a screenshot, kept beside the page (and copied out of the temp dir to look at)
    std::vector<std::string> shot = chromium_flags(dir, "profile_shot");
    const std::string png = dir.file("report.png");
    shot.insert(shot.end(), {"--window-size=1280,3000", "--screenshot=" + png, page_url});
    status = run_chromium(shot, dir.file("shot.txt"), std::chrono::seconds(180));
    ASSERT_EQ(status, 0) << read_text(dir.file("shot.txt.stderr"));
    ASSERT_TRUE(fs::exists(png));
    image screenshot = read_image(png);
    EXPECT_EQ(screenshot.width, 1280);
    fs::path kept = fs::temp_directory_path() / "iblab_study_report_screenshot.png";
    fs::copy_file(png, kept, fs::copy_options::overwrite_existing);
    std::printf("screenshot of the report: %s\n", kept.c_str());
}

// Strict about the version and the required fields, with one line naming the file; no page then.
TEST(study_report, rejects_bad_results_with_one_line) {
    temp_dir dir;
    nlohmann::json good = write_fixture(dir);
    auto expect_rejected = [&](const nlohmann::json& results, const std::string& why,
                               const std::string& raw = "") {
        write_text_file(dir.file("results.json"), raw.empty() ? results.dump(1) : raw);
        fs::remove(dir.file("report.html"));
        script_run run = run_report(dir);
        EXPECT_EQ(run.status, 1) << why;
        EXPECT_NE(run.err.find("results.json"), std::string::npos) << run.err;
        EXPECT_NE(run.err.find(why), std::string::npos) << run.err;
        EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
        EXPECT_FALSE(fs::exists(dir.file("report.html"))) << why;
    };
    nlohmann::json r = good;
    r["schema_version"] = 2;
    expect_rejected(r, "schema_version 2");
    r = good;
    r.erase("schema_version");
    expect_rejected(r, "schema_version");
    r = good;
    r["scenes"][0]["variants"][1].erase("frame_seconds");
    expect_rejected(r, "frame_seconds");
    r = good;
    r["scenes"][0]["variants"][1]["error"]["overall"]["flip_mean"] = nullptr;  // null without a note
    expect_rejected(r, "flip_mean_note");
    r = good;
    r["scenes"][0]["variants"][1]["images"]["error_map"] = "images/tiny/missing.png";
    expect_rejected(r, "missing.png");
    r = good;
    r["budget"]["metric"] = "psnr";
    expect_rejected(r, "psnr");
    std::string nan_text = good.dump(1);
    nan_text.replace(nan_text.find("0.0012"), 6, "NaN");
    expect_rejected(good, "not a finite number", nan_text);
    r = good;
    r["sweeps"][0]["for"][0]["scene"] = "elsewhere";
    expect_rejected(r, "no scene of the study");
    r = good;
    r["sweeps"][1]["non_finite"] = 2;
    expect_rejected(r, "non-finite values");
}

}  // namespace
}  // namespace iblab
