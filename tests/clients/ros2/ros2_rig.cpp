#include "ros2_rig.hpp"

#include <net/if.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "../room_map.hpp"

namespace fa_ros2_test {
namespace {

std::filesystem::path g_dir, g_cyclone;
int g_next_domain = 10;

std::string errnoText(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

// Brings `lo` up (what `ip link set lo up` does) and lists every interface with its flags.
std::string loopbackOnly() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return errnoText("socket");
  ifreq req{};
  std::strncpy(req.ifr_name, "lo", IFNAMSIZ - 1);
  std::string problem;
  if (::ioctl(fd, SIOCGIFFLAGS, &req) != 0) {
    problem = errnoText("SIOCGIFFLAGS lo");
  } else {
    req.ifr_flags = static_cast<short>(req.ifr_flags | IFF_UP);
    if (::ioctl(fd, SIOCSIFFLAGS, &req) != 0) problem = errnoText("SIOCSIFFLAGS lo up");
  }
  if (problem.empty()) {
    struct if_nameindex* all = ::if_nameindex();
    for (struct if_nameindex* i = all; i && i->if_index != 0; ++i) {
      if (std::string(i->if_name) != "lo")
        problem += std::string(" interface ") + i->if_name + " is here too;";
    }
    if (all) ::if_freenameindex(all);
    ifreq check{};
    std::strncpy(check.ifr_name, "lo", IFNAMSIZ - 1);
    if (::ioctl(fd, SIOCGIFFLAGS, &check) != 0 || !(check.ifr_flags & IFF_UP)) problem += " lo is not up;";
  }
  ::close(fd);
  return problem;
}

}  // namespace

const std::filesystem::path& NetnsEnvironment::dir() { return g_dir; }
const std::filesystem::path& NetnsEnvironment::cycloneConfig() { return g_cyclone; }

std::string enterLoopbackNamespace() {
  // Threads share the namespace of the thread that made them: this runs before any thread or DDS participant
  // exists, and every child process (fa-server, fa-bridge) is forked from here afterwards.
  if (::unshare(CLONE_NEWNET) != 0) {
    return errnoText("unshare(CLONE_NEWNET)") +
           ": the ROS 2 tests must run as root (or with CAP_SYS_ADMIN), each in a network namespace with "
           "only "
           "loopback, so that no DDS discovery packet can leave the machine";
  }
  const std::string problem = loopbackOnly();
  return problem.empty() ? "" : "the test's network namespace is not loopback only:" + problem;
}

void NetnsEnvironment::SetUp() {
  g_dir = fa_test::tempDir("bridge-ros2");
  // Cyclone: loopback, no multicast, unicast discovery on 127.0.0.1 with room for 32 participants.
  g_cyclone = g_dir / "cyclonedds.xml";
  std::ofstream(g_cyclone)
      << "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\" "
         "multicast=\"false\"/></Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
         "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>32</"
         "MaxAutoParticipantIndex><Peers>"
         "<Peer Address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>\n";
  ::setenv("CYCLONEDDS_URI", ("file://" + g_cyclone.string()).c_str(), 1);
  ::unsetenv("ROS_DOMAIN_ID");
}

void NetnsEnvironment::TearDown() {
  if (!g_dir.empty() && !::testing::UnitTest::GetInstance()->Failed()) std::filesystem::remove_all(g_dir);
}

Stamp stampNow(double offset) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count() +
                  static_cast<std::int64_t>(offset * 1e9);
  return {static_cast<std::int32_t>(ns / 1000000000), static_cast<std::uint32_t>(ns % 1000000000)};
}

Pose3 pose3(const Pose2& p, double z) {
  Pose3 q;
  q.x = p.x;
  q.y = p.y;
  q.z = z;
  q.qz = std::sin(p.yaw / 2);
  q.qw = std::cos(p.yaw / 2);
  return q;
}

Grid roomGrid(int cells, double resolution) {
  Grid g;
  g.stamp = g.load_time = stampNow();
  g.resolution = static_cast<float>(resolution);
  g.width = g.height = static_cast<std::uint32_t>(cells);
  g.origin.x = g.origin.y = -0.5 * cells * resolution;
  g.data = fa_test::roomCells(cells, resolution);
  return g;
}

Rig::Rig(const std::string& name)
    : name_(name), dir_(NetnsEnvironment::dir() / name), domain_(g_next_domain++) {
  // Room for strangerDomain() below domain 101, the last whose ports are all under 32768.
  if (domain_ >= 50) throw std::runtime_error("more than 40 ROS 2 rigs in one test process");
  std::filesystem::create_directories(dir_ / "maps");
}

Rig::~Rig() {
  stopBridge();
  if (server_) server_->stop();
}

void Rig::start(const std::vector<std::string>& args, const std::vector<std::string>& server_args) {
  server_ = std::make_unique<fa_test::Server>(dir_);
  server_->start(0, (dir_ / "maps").string(), server_args);
  std::vector<std::string> argv = {std::string(FA_BINARY_DIR) + "/clients/fa-bridge",
                                   "--adapter",
                                   "ros2",
                                   "--server",
                                   server_->url(),
                                   "--write-token-file",
                                   server_->tokenFile()};
  // Plans may take longer than the 0.4 s deadline on a loaded CI machine; these tests are not about that.
  if (std::find(args.begin(), args.end(), "--call-deadline") == args.end()) {
    argv.insert(argv.end(), {"--call-deadline", "2"});
  }
  argv.insert(argv.end(), args.begin(), args.end());
  bridge_.start(argv, dir_ / "bridge.err", false,
                {{"ROS_DOMAIN_ID", std::to_string(domain_)},
                 {"CYCLONEDDS_URI", "file://" + NetnsEnvironment::cycloneConfig().string()}});
}

void Rig::stopBridge() { bridge_.stop(SIGTERM); }

bool Rig::runUntil(const std::function<void()>& step, const std::function<bool()>& done,
                   std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  while (Clock::now() < until) {
    if (step) step();
    std::this_thread::sleep_for(50ms);
    if (done()) return true;
  }
  return false;
}

void Rig::waitMatched(Peer& peer, const std::vector<std::string>& topics) {
  const auto until = Clock::now() + 30s;
  for (const auto& t : topics) {
    while (peer.matched(t) == 0) {
      ASSERT_TRUE(bridgeRunning()) << "fa-bridge exited: " << bridgeLog();
      ASSERT_LT(Clock::now(), until) << peer.vendor() << " peer never matched fa-bridge on " << t << "\n"
                                     << bridgeLog();
      std::this_thread::sleep_for(20ms);
    }
  }
}

}  // namespace fa_ros2_test

// gtest's main, but the network namespace first: a failure to make it fails the run (exit 1), it must not
// skip, since CI runs as root and a DDS test outside it would send discovery packets off the machine.
// Listing the tests (ctest's discovery at build time) needs no namespace.
int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (!GTEST_FLAG_GET(list_tests)) {
    const std::string problem = fa_ros2_test::enterLoopbackNamespace();
    if (!problem.empty()) {
      std::fprintf(stderr, "FAIL: %s\n", problem.c_str());
      return 1;
    }
  }
  ::testing::AddGlobalTestEnvironment(new fa_ros2_test::NetnsEnvironment);
  return RUN_ALL_TESTS();
}
