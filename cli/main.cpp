// The `iblab` executable: parses the arguments (cli/commands.cpp declares them) and turns what is
// refused into one line on stderr and one exit status (README, "Exit status").
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>

#include "cli/commands.h"
#include "core/huge_pages.h"
#include "core/version.h"

int main(int argc, char** argv) {
    iblab::advise_heap_as_huge_pages();
    CLI::App app{"iblab: how wrong real-time image-based lighting is, where, and why"};
    app.set_version_flag("--version", std::string("iblab ") + IBLAB_VERSION);
    app.require_subcommand(1);
    int status = 0;
    iblab::cli::add_commands(app, status);
    // CLI11's errors as one line, like the library's (its default adds a "Run with --help" line)
    app.failure_message([](const CLI::App*, const CLI::Error& e) {
        std::string line = e.what();
        std::replace(line.begin(), line.end(), '\n', ' ');
        return "iblab: error: " + line + "\n";
    });
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version arrive as "errors" whose exit code is 0
        return app.exit(e) == 0 ? 0 : iblab::cli::exit_refused;
    } catch (const std::exception& e) {
        fmt::print(stderr, "iblab: error: {}\n", e.what());
        return iblab::cli::exit_refused;
    }
    return status;
}
