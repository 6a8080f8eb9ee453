// The `iblab` command line: every subcommand, its options with the ranges of the values that
// mean something, and the library call made once they parse (cli/commands.cpp). The executable
// (cli/main.cpp) runs it; tests/test_cli_options.cpp walks its declarations.
#pragma once

namespace CLI {
class App;
}

namespace iblab::cli {

/// The exit status of every refused input, whatever refuses it: an option, a file, a value
/// outside its meaning (README, "Exit status").
inline constexpr int exit_refused = 2;

/// Declares every subcommand of `app`; `status` receives the exit status of the commands that
/// report one besides throwing (farm run and farm status: 1 where shards failed).
void add_commands(CLI::App& app, int& status);

}  // namespace iblab::cli
