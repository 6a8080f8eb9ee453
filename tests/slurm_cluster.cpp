#include "tests/slurm_cluster.h"

#include <fmt/core.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <random>
#include <thread>

#include "core/process.h"
#include "farm/local_engine.h"

namespace fs = std::filesystem;

namespace iblab::testing {

namespace {

// a port the kernel says is free on 127.0.0.1 (other than `other`)
int free_port(int other) {
    for (int attempt = 0; attempt < 20; ++attempt) {
        int fd = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        a.sin_port = 0;
        socklen_t len = sizeof a;
        int port = -1;
        if (bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
            getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0)
            port = ntohs(a.sin_port);
        close(fd);
        if (port > 0 && port != other) return port;
    }
    return -1;
}

// waits for the process to exit; SIGKILL after 5 s
void stop_pid_file(const fs::path& pid_file) {
    std::ifstream in(pid_file);
    long pid = 0;
    if (!(in >> pid) || pid <= 1) return;
    if (kill(pid_t(pid), SIGTERM) != 0) return;
    for (int i = 0; i < 100; ++i) {
        if (kill(pid_t(pid), 0) != 0) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    kill(pid_t(pid), SIGKILL);
    for (int i = 0; i < 40 && kill(pid_t(pid), 0) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

// runs a daemon's starter (it forks and exits) with its output in a log, to its exit
int start_daemon(const std::vector<std::string>& argv, const fs::path& log) {
    try {
        return run_process({.argv = argv, .out = appended_to(log.string()), .err = to_stdout()}).status;
    } catch (const std::exception&) {
        return 127;
    }
}

bool wait_for_file(const fs::path& p, double seconds) {
    auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
        std::error_code ec;
        if (fs::exists(p, ec) && fs::file_size(p, ec) > 0) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return false;
}

}  // namespace

std::string slurm_cluster::missing_requirements() {
    std::string missing;
    for (const char* p : {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "scontrol", "sinfo"})
        if (!program_available(p) && !program_available(std::string("/usr/sbin/") + p))
            missing += std::string(" ") + p;
    if (!missing.empty())
        return "the Slurm test needs Debian's slurm-wlm and munge (missing:" + missing +
               "; make test installs them)";
    if (geteuid() != 0) return "the Slurm test runs the daemons as root (SlurmUser=root); run it as root";
    return "";
}

slurm_cluster::slurm_cluster(int cpus) {
    if (const char* c = std::getenv("SLURM_CONF")) had_conf_ = true, previous_conf_ = c;
    char name[] = "/tmp/iblab-slurm-XXXXXX";
    if (!mkdtemp(name)) {
        problem_ = "cannot make a folder in /tmp";
        return;
    }
    dir_ = name;
    fs::create_directories(dir_ / "state");
    fs::create_directories(dir_ / "spool");
    // a 1 KiB random key, readable by root only
    {
        std::random_device rd;
        std::ofstream key(dir_ / "munge.key", std::ios::binary);
        for (int i = 0; i < 1024; ++i) key.put(char(rd() & 0xff));
    }
    fs::permissions(dir_ / "munge.key", fs::perms::owner_read, fs::perm_options::replace);
    std::string d = dir_.string();
    auto sbin = [](const char* p) {
        return program_available(p) ? std::string(p) : std::string("/usr/sbin/") + p;
    };
    int munge = start_daemon({sbin("munged"), "--force", "--key-file=" + d + "/munge.key",
                              "--socket=" + d + "/munge.socket", "--pid-file=" + d + "/munged.pid",
                              "--log-file=" + d + "/munged.log", "--seed-file=" + d + "/munge.seed"},
                             dir_ / "munged.out");
    if (munge != 0 || !wait_for_file(dir_ / "munged.pid", 10)) {
        problem_ = fmt::format(
            "munged did not start (exit status {}): {}", munge,
            file_tail((dir_ / "munged.out").string(), 5) + file_tail((dir_ / "munged.log").string(), 5));
        stop_all();
        return;
    }
    int ctld_port = free_port(-1), slurmd_port = free_port(ctld_port);
    std::ofstream out(dir_ / "slurm.conf");
    out << "ClusterName=iblabtest\n"
        << "SlurmctldHost=localhost(127.0.0.1)\n"
        << "SlurmctldPort=" << ctld_port << "\n"
        << "SlurmdPort=" << slurmd_port << "\n"
        << "SlurmUser=root\nSlurmdUser=root\n"
        << "AuthType=auth/munge\nAuthInfo=socket=" << d << "/munge.socket\nCredType=cred/munge\n"
        << "StateSaveLocation=" << d << "/state\nSlurmdSpoolDir=" << d << "/spool\n"
        << "SlurmctldPidFile=" << d << "/slurmctld.pid\nSlurmdPidFile=" << d << "/slurmd.pid\n"
        << "SlurmctldLogFile=" << d << "/slurmctld.log\nSlurmdLogFile=" << d << "/slurmd.log\n"
        << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
        << "SelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n"
        << "ReturnToService=2\nMpiDefault=none\n"
        << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
        << "SchedulerType=sched/backfill\nSchedulerParameters=sched_interval=1\n"
        << "MinJobAge=600\n"
        << "NodeName=localhost NodeAddr=127.0.0.1 CPUs=" << cpus << " RealMemory=1000 State=UNKNOWN\n"
        << "PartitionName=cpu Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
    out.close();
    setenv("SLURM_CONF", conf().c_str(), 1);
    int ctld = start_daemon({sbin("slurmctld"), "-c", "-f", conf()}, dir_ / "slurmctld.out");
    int slurmd = start_daemon({sbin("slurmd"), "-c", "-f", conf(), "-N", "localhost"}, dir_ / "slurmd.out");
    if (ctld != 0 || slurmd != 0) {
        problem_ =
            fmt::format("slurmctld (exit status {}) or slurmd ({}) did not start; see {}", ctld, slurmd, d);
        stop_all();
        return;
    }
    // the node idle
    auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < end) {
        process_result s = run_process(
            {.argv = {"sinfo", "--noheader", "--format=%t"}, .out = to_pipe(), .err = to_parent()});
        if (s.status == 0 && s.out.find("idle") != std::string::npos) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    problem_ =
        fmt::format("the node did not become idle within 60 s; see {}/slurmctld.log and slurmd.log", d);
    stop_all();
}

slurm_cluster::~slurm_cluster() {
    stop_all();
    std::error_code ignored;
    if (!dir_.empty()) fs::remove_all(dir_, ignored);
}

void slurm_cluster::stop_all() {
    stop_pid_file(dir_ / "slurmd.pid");
    stop_pid_file(dir_ / "slurmctld.pid");
    stop_pid_file(dir_ / "munged.pid");
    if (had_conf_)
        setenv("SLURM_CONF", previous_conf_.c_str(), 1);
    else
        unsetenv("SLURM_CONF");
}

}  // namespace iblab::testing
