// Start-up: every command and every test that runs iblab pays it. OpenImageIO (some 260 shared
// libraries, 0.4 s) is loaded only by a command that reads or draws an image of a format other
// than EXR (core/openimageio_module.h). The goal (50 ms, 30 MB) is measured by hand and in notes;
// these bounds are generous, to see a regression, not to time the machine.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/huge_pages.h"
#include "core/process.h"
#include "tests/temp_files.h"

namespace iblab {
namespace {

using testing::temp_dir;

// What the dynamic loader says it loads for `iblab ARGS...` (LD_DEBUG=libs), with its stderr.
std::string loaded_libraries(const std::vector<std::string>& args) {
    std::vector<std::string> argv{"env", "LD_DEBUG=libs", IBLAB_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    process_result r = run_process({.argv = argv, .out = to_null(), .err = to_pipe()});
    EXPECT_EQ(r.status, 0) << r.err;
    return r.err;
}

TEST(startup, version_answers_within_a_generous_bound) {
    double best = 1e9;
    for (int run = 0; run < 5; ++run) {
        auto start = std::chrono::steady_clock::now();
        process_result r = run_process({.argv = {IBLAB_BINARY, "--version"}, .out = to_pipe()});
        best =
            std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
        ASSERT_EQ(r.status, 0);
        EXPECT_EQ(r.out.rfind("iblab ", 0), 0u) << r.out;
    }
    EXPECT_LT(best, 0.3) << "iblab --version took " << best << " s at best of 5";
}

TEST(startup, openimageio_is_loaded_only_by_a_command_that_needs_it) {
    EXPECT_EQ(loaded_libraries({"--version"}).find("libOpenImageIO"), std::string::npos);
    // a render of a scene whose images are all EXR, its preview PNG included
    temp_dir dir;
    std::string exr_only =
        loaded_libraries({"render", std::string(IBLAB_SCENES) + "/default.json", "--spp", "1", "--width",
                          "16", "--height", "12", "-q", "-o", dir.file("r.exr")});
    EXPECT_EQ(exr_only.find("libOpenImageIO"), std::string::npos);
    // compare's error map draws its colour bar's labels with OpenImageIO
    std::string with_map = loaded_libraries({"compare", dir.file("r.exr"), dir.file("r.exr"), "--map",
                                             dir.file("map.png"), "-o", dir.file("c.json")});
    EXPECT_NE(with_map.find("libiblab_openimageio.so"), std::string::npos);
}

// iblab's main advises its heap as transparent huge pages (a small render's start-up was a third
// page faults): an allocation made after it lies in a mapping the kernel may back with them.
TEST(startup, the_heap_is_advised_as_huge_pages) {
#if defined(__SANITIZE_ADDRESS__)
    GTEST_SKIP() << "AddressSanitizer's allocator has its own memory, not glibc's heap";
#endif
    std::ifstream mode("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string modes((std::istreambuf_iterator<char>(mode)), std::istreambuf_iterator<char>());
    if (modes.find("[never]") != std::string::npos || modes.empty()) GTEST_SKIP() << "THP is off here";
    advise_heap_as_huge_pages();
    std::vector<char> block(size_t(8) << 20, 1);
    uintptr_t at = uintptr_t(block.data() + block.size() / 2);  // its ends may lie outside 2 MiB bounds
    std::ifstream smaps("/proc/self/smaps");
    bool inside = false, found = false;
    for (std::string line; std::getline(smaps, line);) {
        unsigned long begin = 0, end = 0;
        if (std::sscanf(line.c_str(), "%lx-%lx", &begin, &end) == 2) inside = begin <= at && at < end;
        if (inside && line.rfind("THPeligible:", 0) == 0) {
            EXPECT_NE(line.find('1'), std::string::npos) << line;
            found = true;
        }
    }
    EXPECT_TRUE(found) << "no mapping of /proc/self/smaps holds the block";
}

}  // namespace
}  // namespace iblab
