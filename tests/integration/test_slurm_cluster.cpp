// A sweep on a real SLURM cluster: a private one-node cluster on this machine (munged with
// its own key and socket, slurmctld and slurmd from Debian's slurm-wlm with a private
// slurm.conf, everything under a temporary directory), a 4-task array job submitted
// through `scstudio batch slurm --submit`, its dependent merge job, and the merged database
// compared with an unsharded local run: the same rows and numbers. ctest label `slurm`.
// Without the packages the test skips (naming them); under CI it fails instead.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "core/batch/batch_db.h"
#include "support/cli_process.h"
#include "support/test_paths.h"

namespace scs {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kPrograms[] = {"/usr/sbin/munged", "/usr/sbin/slurmctld", "/usr/sbin/slurmd",
                                     "/usr/bin/sbatch",  "/usr/bin/squeue",     "/usr/bin/sinfo",
                                     "/usr/bin/scancel"};

// Under CI (.ci/run sets SCS_REQUIRE_EXTERNAL_DATA=1; CI services set CI=true) a missing
// cluster is a failure, not a skip.
bool required() {
  const char* ci = std::getenv("CI");
  return test::external_data_required() || (ci != nullptr && std::string(ci) == "true");
}

std::string missing_programs() {
  std::string missing;
  for (const char* p : kPrograms) {
    if (::access(p, X_OK) != 0) missing += std::string(missing.empty() ? "" : ", ") + p;
  }
  return missing;
}

int free_port() {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t n = sizeof a;
  ::bind(s, reinterpret_cast<sockaddr*>(&a), sizeof a);
  ::getsockname(s, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(s);
  return ntohs(a.sin_port);
}

// `argv`'s stdout (stderr too), waiting for it.
std::string output_of(const std::vector<std::string>& argv) {
  int fd[2];
  if (::pipe(fd) != 0) return "";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fd[1], 1);
    ::dup2(fd[1], 2);
    ::close(fd[0]);
    ::close(fd[1]);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(fd[1]);
  std::string out;
  char buf[4096];
  for (ssize_t k; (k = ::read(fd[0], buf, sizeof buf)) > 0;)
    out.append(buf, static_cast<std::size_t>(k));
  ::close(fd[0]);
  ::waitpid(pid, nullptr, 0);
  return out;
}

// munged, slurmctld and slurmd in their own process groups; the destructor cancels what
// is queued and stops them (also when the test failed half-way).
class PrivateCluster {
 public:
  explicit PrivateCluster(std::string dir) : dir_(std::move(dir)) {}
  ~PrivateCluster() {
    if (ready_) (void)output_of({"/usr/bin/scancel", "--full", "--quiet", "-u", "root"});
    for (auto it = daemons_.rbegin(); it != daemons_.rend(); ++it) stop(*it);
  }
  PrivateCluster(const PrivateCluster&) = delete;
  PrivateCluster& operator=(const PrivateCluster&) = delete;

  [[nodiscard]] const std::string& conf() const { return conf_; }

  // "" when the node is idle; else what went wrong.
  std::string start() {
    for (const char* d : {"/munge", "/state", "/spool", "/log"}) fs::create_directories(dir_ + d);
    ::chmod((dir_ + "/munge").c_str(), 0700);
    const std::string key = dir_ + "/munge/munge.key";
    {
      std::ifstream random("/dev/urandom", std::ios::binary);
      std::string bytes(1024, '\0');
      random.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
      test::write_file(key, bytes);
    }
    ::chmod(key.c_str(), 0400);
    const std::string socket = dir_ + "/munge/munge.socket";
    spawn({"/usr/sbin/munged", "--foreground", "--force", "--socket=" + socket, "--key-file=" + key,
           "--pid-file=" + dir_ + "/munge/munged.pid", "--log-file=" + dir_ + "/log/munged.log",
           "--seed-file=" + dir_ + "/munge/seed"},
          dir_ + "/log/munged.out");
    if (!wait_for([&] { return fs::exists(socket); }, 15)) return "munged did not start";
    write_conf(socket);
    spawn({"/usr/sbin/slurmctld", "-D", "-i", "-f", conf_}, dir_ + "/log/slurmctld.out");
    spawn({"/usr/sbin/slurmd", "-D", "-N", "localhost", "-f", conf_}, dir_ + "/log/slurmd.out");
    if (!wait_for([] { return output_of({"/usr/bin/sinfo", "-h", "-o", "%T"}) == "idle\n"; }, 60)) {
      return "the node did not become idle within 60 s";
    }
    ready_ = true;
    return "";
  }

  // Whether none of `jobs` is in the queue any more.
  [[nodiscard]] static bool finished(const std::string& jobs) {
    return output_of({"/usr/bin/squeue", "-h", "-j", jobs, "-o", "%i"}).empty();
  }

  // Every log of the daemons and the jobs, for a failure's message.
  [[nodiscard]] std::string logs() const {
    std::string all;
    for (const auto& e : fs::recursive_directory_iterator(dir_)) {
      const std::string p = e.path().string();
      if (e.is_regular_file() && (p.ends_with(".log") || p.ends_with(".out"))) {
        all += "==> " + p + " <==\n" + test::read_file(p) + "\n";
      }
    }
    return all;
  }

  template <typename F>
  static bool wait_for(F done, int timeout_s) {
    const auto deadline = Clock::now() + std::chrono::seconds(timeout_s);
    while (!done()) {
      if (Clock::now() > deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
    }
    return true;
  }

 private:
  void write_conf(const std::string& socket) {
    conf_ = dir_ + "/slurm.conf";
    const std::string node = output_of({"/usr/sbin/slurmd", "-C"});
    // "NodeName=vm CPUs=2 Boards=1 ..." on its first line: the machine's CPUs.
    std::string hardware = node.substr(0, node.find('\n'));
    hardware = hardware.substr(hardware.find(' ') + 1);
    hardware = hardware.substr(0, hardware.find(" RealMemory"));
    std::ostringstream c;
    c << "ClusterName=scstest\nSlurmctldHost=localhost\nSlurmUser=root\nSlurmdUser=root\n"
      << "SlurmctldPort=" << free_port() << "\nSlurmdPort=" << free_port() << "\n"
      << "AuthType=auth/munge\nCredType=cred/munge\nAuthInfo=socket=" << socket << "\n"
      << "StateSaveLocation=" << dir_ << "/state\nSlurmdSpoolDir=" << dir_ << "/spool\n"
      << "SlurmctldPidFile=" << dir_ << "/slurmctld.pid\nSlurmdPidFile=" << dir_
      << "/slurmd.pid\nSlurmctldLogFile=" << dir_ << "/log/slurmctld.log\nSlurmdLogFile=" << dir_
      << "/log/slurmd.log\n"
      << "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
      << "JobAcctGatherType=jobacct_gather/none\nAccountingStorageType=accounting_storage/none\n"
      << "SchedulerType=sched/backfill\nSelectType=select/cons_tres\n"
      << "SelectTypeParameters=CR_Core\nMpiDefault=none\nReturnToService=2\n"
      << "NodeName=localhost " << hardware << " State=UNKNOWN\n"
      << "PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
    test::write_file(conf_, c.str());
    // sinfo, sbatch and squeue (ours and scstudio's children) talk to this cluster only.
    ::setenv("SLURM_CONF", conf_.c_str(), 1);
  }

  void spawn(const std::vector<std::string>& argv, const std::string& log) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::setsid();  // its own process group, stopped as one
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      std::vector<char*> args;
      for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    daemons_.push_back(pid);
  }

  static void stop(pid_t pid) {
    ::kill(-pid, SIGTERM);
    for (int i = 0; i < 40; ++i) {
      if (::waitpid(pid, nullptr, WNOHANG) == pid) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    ::kill(-pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
  }

  std::string dir_, conf_;
  std::vector<pid_t> daemons_;
  bool ready_ = false;
};

// 12 short runs: reaching and the shelf task (classic modes; the direct scheme cannot run
// there, so failed rows travel through the cluster too).
constexpr const char* kSweep =
    "id: slurm-sweep\n"
    "robots: [panda]\n"
    "tasks:\n"
    "  reach: {scene: table, kind: reach_grasp, time_limit_s: 0.3}\n"
    "  shelf: {scene: shelf, kind: shelf, objects: [shelf_can], time_limit_s: 0.2}\n"
    "controls:\n"
    "  direct: {scheme: direct}\n"
    "  classic: {scheme: classic_modes}\n"
    "users: [beginner, expert]\n"
    "seeds: [1, 2]\n"
    "record: {samples_hz: 10}\n";

TEST(SlurmCluster, AnArrayJobOfASweepMergesToTheRowsOfALocalRun) {
  const std::string missing = missing_programs();
  if (!missing.empty() || ::geteuid() != 0) {
    const std::string why = !missing.empty() ? "missing " + missing +
                                                   " (Debian packages slurm-wlm and munge; "
                                                   "tools/setup-debian.sh installs them)"
                                             : "the private cluster's daemons run as root";
    if (required()) FAIL() << "a SLURM cluster is required here (CI): " << why;
    GTEST_SKIP() << why;
  }
  const auto start = Clock::now();
  const std::string dir = test::make_temp_dir("slurm-cluster");
  PrivateCluster cluster(dir + "/cluster");
  const std::string up = cluster.start();
  ASSERT_EQ(up, "") << cluster.logs();

  const std::string spec = dir + "/sweep.yaml";
  test::write_file(spec, kSweep);
  const auto submitted = test::run_scstudio(
      {"batch", "slurm", spec, "--out", dir + "/job", "--array-size", "4", "--submit", "--json"});
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err << cluster.logs();
  const nlohmann::json j = nlohmann::json::parse(submitted.out);
  const std::string jobs =
      j["array_job_id"].get<std::string>() + "," + j["merge_job_id"].get<std::string>();
  ASSERT_TRUE(PrivateCluster::wait_for([&] { return PrivateCluster::finished(jobs); }, 300))
      << "jobs " << jobs << " still queued after 300 s\n"
      << output_of({"/usr/bin/squeue"}) << cluster.logs()
      << test::read_file(dir + "/job/logs/merge.out");
  ASSERT_TRUE(fs::exists(dir + "/job/results.db")) << cluster.logs();
  EXPECT_THAT(test::read_file(dir + "/job/logs/merge.out"),
              ::testing::HasSubstr("merged 4 databases into " + dir +
                                   "/job/results.db: 12 runs copied, 0 there before, 0 of 12 "
                                   "missing"));

  // Each array task ran its own quarter (its shard from SLURM's variables).
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(batch::done_runs(dir + "/job/shard-" + std::to_string(k) + ".db").size(), 3u)
        << "array task " << k;
  }
  const auto local = test::run_scstudio({"batch", "run", spec, "--out", dir + "/local.db"});
  ASSERT_EQ(local.exit_code, 1) << local.err;  // the shelf's direct runs cannot run
  const Expected<std::vector<batch::RunRecord>> a = batch::read_run_records(dir + "/local.db");
  const Expected<std::vector<batch::RunRecord>> b =
      batch::read_run_records(dir + "/job/results.db");
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->size(), 12u);
  ASSERT_EQ(b->size(), 12u);
  for (std::size_t i = 0; i < a->size(); ++i) {
    EXPECT_EQ((*a)[i], (*b)[i]) << "run " << (*a)[i].participant_id;
  }
  std::printf("SLURM test wall time: %.1f s\n",
              std::chrono::duration<double>(Clock::now() - start).count());
}

}  // namespace
}  // namespace scs
