// The tree keeps the layout the README's table states: each part (a folder, a library) includes
// and links only itself and the parts below it in the table; Embree is behind one file, Ceres in
// one folder, child processes are started by one file; no part holds more than a third of the
// code; every part has its row.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace iblab {
namespace {

namespace fs = std::filesystem;
const fs::path root = IBLAB_SOURCE_DIR;

std::string read_text(const fs::path& path) {
    std::ifstream in(path);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The parts in the README's layout table, top to bottom: the rows whose library is iblab's.
std::vector<std::string> parts_top_to_bottom() {
    std::string readme = read_text(root / "README.md");
    size_t at = readme.find("\n## Layout\n");
    EXPECT_NE(at, std::string::npos) << "README.md has no ## Layout section";
    std::string section = readme.substr(at, readme.find("\n## ", at + 1) - at);
    std::vector<std::string> parts;
    std::regex row(R"(\n\| `(\w+)/` \| `iblab\w*`[^|]*\|)");
    for (std::sregex_iterator m(section.begin(), section.end(), row), end; m != end; ++m)
        parts.push_back((*m)[1]);
    return parts;
}

// Every source file of a folder (and below it), by path from the root.
std::vector<fs::path> sources(const fs::path& folder) {
    std::vector<fs::path> files;
    for (const auto& entry : fs::recursive_directory_iterator(root / folder)) {
        std::string ext = entry.path().extension().string();
        if (entry.is_regular_file() && (ext == ".cpp" || ext == ".h" || ext == ".py"))
            files.push_back(fs::relative(entry.path(), root));
    }
    return files;
}

// Each part's place from the bottom (core 0), the README's order reversed.
std::map<std::string, int> ranks() {
    std::vector<std::string> parts = parts_top_to_bottom();
    std::map<std::string, int> rank;
    for (size_t i = 0; i < parts.size(); ++i) rank[parts[i]] = int(parts.size() - 1 - i);
    return rank;
}

TEST(layout, every_library_folder_has_its_row_and_every_row_its_folder) {
    std::vector<std::string> parts = parts_top_to_bottom();
    ASSERT_GE(parts.size(), 8u);
    EXPECT_EQ(parts.back(), "core");
    std::set<std::string> listed(parts.begin(), parts.end());
    std::regex target(R"(add_library\((iblab\w*))");
    for (const auto& entry : fs::directory_iterator(root)) {
        fs::path cmake = entry.path() / "CMakeLists.txt";
        std::string name = entry.path().filename().string();
        if (!entry.is_directory() || !fs::exists(cmake)) continue;
        std::smatch m;
        std::string text = read_text(cmake);
        if (std::regex_search(text, m, target)) {
            EXPECT_TRUE(listed.count(name))
                << name << "/ builds " << m[1] << " and has no row in README.md's layout";
        }
    }
    for (const std::string& part : parts) EXPECT_TRUE(fs::exists(root / part / "CMakeLists.txt")) << part;
}

TEST(layout, includes_and_links_point_down_the_parts) {
    std::map<std::string, int> rank = ranks();
    std::regex include(R"(#include "(\w+)/[^"]+")"), link(R"(\biblab_(\w+))");
    for (const auto& [part, r] : rank) {
        for (const fs::path& file : sources(part)) {
            std::string text = read_text(root / file);
            for (std::sregex_iterator m(text.begin(), text.end(), include), end; m != end; ++m) {
                auto used = rank.find((*m)[1]);
                if (used != rank.end()) {
                    EXPECT_LE(used->second, r)
                        << file.string() << " includes " << (*m)[0] << ", a part above " << part << "/";
                }
            }
        }
        std::string cmake = read_text(root / part / "CMakeLists.txt");
        for (std::sregex_iterator m(cmake.begin(), cmake.end(), link), end; m != end; ++m) {
            auto used = rank.find((*m)[1]);
            if (used != rank.end()) {
                EXPECT_LE(used->second, r)
                    << part << "/CMakeLists.txt links " << (*m)[0] << ", a part above it";
            }
        }
    }
}

// The files of the whole tree (parts, tests, benchmarks, fuzzers) that match `pattern`.
std::set<std::string> files_matching(const std::regex& pattern) {
    std::set<std::string> found;
    std::vector<std::string> folders = parts_top_to_bottom();
    folders.insert(folders.end(), {"tests", "bench", "fuzz"});
    for (const std::string& folder : folders)
        for (const fs::path& file : sources(folder)) {
            if (file.extension() == ".py") continue;
            std::string text = read_text(root / file);
            if (std::regex_search(text, pattern)) found.insert(file.string());
        }
    return found;
}

TEST(layout, embree_openimageio_behind_one_file_ceres_in_one_folder_processes_started_by_one_file) {
    // the words are split so that this file does not match itself
    const std::string include = "#include <";
    EXPECT_EQ(files_matching(std::regex(include + "embree3/")), std::set<std::string>{"renderer/bvh.cpp"});
    for (const std::string& file : files_matching(std::regex(include + "ceres/")))
        EXPECT_EQ(file.substr(0, 4), "fit/") << file << " uses Ceres";
    for (const std::string& part : parts_top_to_bottom()) {
        if (part != "fit") {
            EXPECT_EQ(read_text(root / part / "CMakeLists.txt").find("Ceres"), std::string::npos) << part;
        }
    }
    EXPECT_EQ(files_matching(std::regex(include + "OpenImageIO/")),
              std::set<std::string>{"core/openimageio_module.cpp"});
    for (const std::string& part : parts_top_to_bottom()) {
        std::istringstream cmake(read_text(root / part / "CMakeLists.txt"));
        for (std::string line; std::getline(cmake, line);)
            if (line.find("OpenImageIO::") != std::string::npos) {
                EXPECT_TRUE(part == "core" && line.rfind("target_link_libraries(iblab_openimageio ", 0) == 0)
                    << part << "/CMakeLists.txt: " << line << ": only the module links OpenImageIO";
            }
    }
    std::string starts = std::string("\\b(posix_") + "spawnp?|fork|popen|system|exec[lv]p?e?)\\s*\\(";
    EXPECT_EQ(files_matching(std::regex(starts)), std::set<std::string>{"core/process.cpp"});
}

TEST(layout, no_part_holds_more_than_a_third_of_the_code) {
    std::map<std::string, size_t> lines;
    size_t total = 0;
    for (const std::string& part : parts_top_to_bottom())
        for (const fs::path& file : sources(part)) {
            std::string text = read_text(root / file);
            size_t n = size_t(std::count(text.begin(), text.end(), '\n'));
            lines[part] += n;
            total += n;
        }
    ASSERT_GT(total, 0u);
    for (const auto& [part, n] : lines)
        EXPECT_LE(3 * n, total) << part << "/ holds " << n << " of the parts' " << total << " lines";
}

}  // namespace
}  // namespace iblab
