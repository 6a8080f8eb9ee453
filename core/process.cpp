#include "core/process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <thread>

#include "core/error.h"

extern char** environ;

namespace iblab {

namespace {

using clock = std::chrono::steady_clock;

// the exit status of a waitpid status word: the code, or 128 + the signal
int exit_status(int wait_status) {
    if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
    if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
    return -1;
}

struct spawn_setup {
    posix_spawn_file_actions_t actions;
    posix_spawnattr_t attributes;
    spawn_setup() {
        posix_spawn_file_actions_init(&actions);
        posix_spawnattr_init(&attributes);
    }
    ~spawn_setup() {
        posix_spawn_file_actions_destroy(&actions);
        posix_spawnattr_destroy(&attributes);
    }
    spawn_setup(const spawn_setup&) = delete;
    spawn_setup& operator=(const spawn_setup&) = delete;
};

// the read and write ends of a pipe, closed on every exec
struct pipe_ends {
    int read = -1, write = -1;
    void open(const std::string& program) {
        int fds[2];
        if (pipe2(fds, O_CLOEXEC) != 0)
            throw error(program, std::string("cannot make a pipe: ") + std::strerror(errno));
        read = fds[0];
        write = fds[1];
    }
    static void close_end(int& fd) {
        if (fd >= 0) close(fd);
        fd = -1;
    }
    ~pipe_ends() {
        close_end(read);
        close_end(write);
    }
};

void redirect(spawn_setup& s, int fd, const output_to& to, const pipe_ends& pipe) {
    switch (to.where) {
        case output_to::kind::null:
            posix_spawn_file_actions_addopen(&s.actions, fd, "/dev/null", O_WRONLY, 0);
            break;
        case output_to::kind::parent: break;
        case output_to::kind::file:
            posix_spawn_file_actions_addopen(&s.actions, fd, to.file.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                             0644);
            break;
        case output_to::kind::append:
            posix_spawn_file_actions_addopen(&s.actions, fd, to.file.c_str(), O_WRONLY | O_CREAT | O_APPEND,
                                             0644);
            break;
        case output_to::kind::pipe: posix_spawn_file_actions_adddup2(&s.actions, pipe.write, fd); break;
        case output_to::kind::out: posix_spawn_file_actions_adddup2(&s.actions, 1, fd); break;
    }
}

pid_t spawn(const process_options& o, const pipe_ends& out, const pipe_ends& err) {
    IBLAB_CHECK(!o.argv.empty());
    IBLAB_CHECK(o.out.where != output_to::kind::out);
    spawn_setup s;
    posix_spawn_file_actions_addopen(&s.actions, 0, "/dev/null", O_RDONLY, 0);
    redirect(s, 1, o.out, out);
    redirect(s, 2, o.err, err);
    if (o.own_group) {
        posix_spawnattr_setflags(&s.attributes, POSIX_SPAWN_SETPGROUP);
        posix_spawnattr_setpgroup(&s.attributes, 0);
    }
    std::vector<char*> argv;
    for (const std::string& a : o.argv) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (int e = posix_spawnp(&pid, argv[0], &s.actions, &s.attributes, argv.data(), environ); e != 0)
        throw error(o.argv[0], std::string("cannot be started: ") + std::strerror(e));
    return pid;
}

void kill_child(pid_t pid, bool group) {
    kill(group ? -pid : pid, SIGKILL);
}

}  // namespace

pid_t start_process(const process_options& o) {
    IBLAB_CHECK(o.out.where != output_to::kind::pipe && o.err.where != output_to::kind::pipe);
    IBLAB_CHECK(o.timeout_seconds == 0);
    return spawn(o, {}, {});
}

process_result run_process(const process_options& o) {
    pipe_ends out, err;
    if (o.out.where == output_to::kind::pipe) out.open(o.argv.at(0));
    if (o.err.where == output_to::kind::pipe) err.open(o.argv.at(0));
    const pid_t pid = spawn(o, out, err);
    pipe_ends::close_end(out.write);
    pipe_ends::close_end(err.write);
    const bool timed = o.timeout_seconds > 0;
    const auto deadline = clock::now() + std::chrono::duration_cast<clock::duration>(
                                             std::chrono::duration<double>(o.timeout_seconds));
    process_result result;
    auto remaining_ms = [&] {
        return int(std::max<long>(
            0, std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now()).count()));
    };
    auto time_out = [&] {
        kill_child(pid, o.own_group);
        result.timed_out = true;
    };

    // read the pipes until both are closed (or the time is up)
    std::string* text[2] = {&result.out, &result.err};
    int* fds[2] = {&out.read, &err.read};
    while (!result.timed_out && (out.read >= 0 || err.read >= 0)) {
        pollfd polled[2];
        int count = 0, which[2];
        for (int i = 0; i < 2; ++i)
            if (*fds[i] >= 0) polled[count] = {*fds[i], POLLIN, 0}, which[count++] = i;
        int ready = poll(polled, nfds_t(count), timed ? remaining_ms() : -1);
        if (ready < 0 && errno == EINTR) continue;
        if (ready == 0 && timed) {
            time_out();
            break;
        }
        for (int k = 0; k < count; ++k) {
            if (!(polled[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            char buffer[4096];
            ssize_t n = read(polled[k].fd, buffer, sizeof buffer);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0)
                pipe_ends::close_end(*fds[which[k]]);
            else
                text[which[k]]->append(buffer, size_t(n));
        }
    }

    // then its end
    int status = 0;
    for (;;) {
        pid_t done = waitpid(pid, &status, timed && !result.timed_out ? WNOHANG : 0);
        if (done == pid) break;
        if (done < 0 && errno != EINTR) throw error(o.argv[0], "lost its process");
        if (done == 0) {
            if (remaining_ms() == 0)
                time_out();
            else
                std::this_thread::sleep_for(std::chrono::milliseconds(std::min(20, remaining_ms())));
        }
    }
    // whatever the child left running in its group
    if (o.own_group) kill_child(pid, true);
    result.status = exit_status(status);
    return result;
}

std::optional<int> exit_status_if_ended(pid_t pid) {
    int status = 0;
    pid_t done;
    while ((done = waitpid(pid, &status, WNOHANG)) < 0 && errno == EINTR) {
    }
    if (done == 0) return std::nullopt;
    return done == pid ? exit_status(status) : -1;
}

int wait_for_exit(pid_t pid) {
    int status = 0;
    pid_t done;
    while ((done = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
    return done == pid ? exit_status(status) : -1;
}

std::string find_program(const std::string& name) {
    if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
    size_t start = 0;
    while (start <= dirs.size()) {
        size_t end = dirs.find(':', start);
        if (end == std::string::npos) end = dirs.size();
        std::string dir = dirs.substr(start, end - start);
        if (!dir.empty() && access((dir + "/" + name).c_str(), X_OK) == 0) return dir + "/" + name;
        start = end + 1;
    }
    return "";
}

bool program_available(const std::string& name) {
    return !find_program(name).empty();
}

std::string this_executable() {
    std::error_code ec;
    std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) throw error("/proc/self/exe", "cannot tell where the iblab executable is");
    return p.string();
}

std::string shell_quoted(const std::string& text) {
    std::string out = "'";
    for (char c : text) {
        if (c == '\'')
            out += "'\\''";
        else
            out += c;
    }
    out += '\'';
    return out;
}

std::string shell_command_line(const std::vector<std::string>& argv) {
    std::string out;
    for (const std::string& a : argv) {
        if (!out.empty()) out += ' ';
        out += shell_quoted(a);
    }
    return out;
}

}  // namespace iblab
