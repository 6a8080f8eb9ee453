// Child processes, started without a shell (posix_spawn: arguments are never parsed or quoted):
// every program that iblab, its tests and its benchmarks start goes through here.
#pragma once

#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

namespace iblab {

/// Where a child's stdout or stderr goes.
struct output_to {
    enum class kind {
        null,    // /dev/null
        parent,  // this process's own stream
        file,    // a file, emptied first
        append,  // the end of a file
        pipe,    // read back into process_result (run_process only)
        out,     // for stderr: wherever stdout goes (2>&1)
    };
    kind where = kind::null;
    std::string file;  // for file and append
};
inline output_to to_null() {
    return {};
}
inline output_to to_parent() {
    return {output_to::kind::parent, {}};
}
inline output_to to_file(std::string file) {
    return {output_to::kind::file, std::move(file)};
}
inline output_to appended_to(std::string file) {
    return {output_to::kind::append, std::move(file)};
}
inline output_to to_pipe() {
    return {output_to::kind::pipe, {}};
}
inline output_to to_stdout() {
    return {output_to::kind::out, {}};
}

struct process_options {
    std::vector<std::string> argv;  // argv[0] is looked up on PATH when it has no '/'
    output_to out = to_null();      // stdin is always /dev/null
    output_to err = to_parent();
    double timeout_seconds = 0;  // > 0: killed (SIGKILL) once it has run this long
    bool own_group = false;      // a process group of its own, killed whole when the run ends
};

struct process_result {
    int status = -1;         // the exit code, or 128 + N when signal N ended it
    bool timed_out = false;  // killed at timeout_seconds
    std::string out, err;    // what it wrote, for the streams that went to a pipe
};

/// Runs the child to its end, or to its timeout, reading its pipes as it goes. Throws
/// iblab::error naming argv[0] when it cannot be started.
process_result run_process(const process_options& options);

/// Starts the child and returns its pid at once (no pipes, no timeout: run_process has them);
/// throws as run_process. Its end is seen by exit_status_if_ended or wait_for_exit.
pid_t start_process(const process_options& options);

/// A started child's exit status once it has ended (it is then reaped), nullopt while it runs;
/// -1 for a pid that is not a child of this process.
std::optional<int> exit_status_if_ended(pid_t pid);

/// Waits for a started child to end; its exit status as exit_status_if_ended's.
int wait_for_exit(pid_t pid);

/// Whether a program is on PATH (or, with a '/', executable there).
bool program_available(const std::string& name);

/// The first executable `name` on PATH, "" if there is none.
std::string find_program(const std::string& name);

/// The running executable's absolute path (/proc/self/exe).
std::string this_executable();

/// Text in single quotes for the shell, for the scripts iblab writes (Slurm's batch scripts).
std::string shell_quoted(const std::string& text);

/// argv as one shell command line, every word quoted.
std::string shell_command_line(const std::vector<std::string>& argv);

}  // namespace iblab
