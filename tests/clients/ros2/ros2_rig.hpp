#pragma once

// The ROS 2 interoperability rig: this test process is the ROS 2 robot, a DDS peer built on a second vendor
// (Fast DDS, or Cyclone) from the same IDL, speaking to the real `fa-bridge --adapter ros2` and the real
// fa-server behind it. Every process runs in a network namespace of this test process's own with only
// loopback, and every participant discovers its peers by unicast on 127.0.0.1
// (/work/shared/notes/ros2-dds.md): no DDS packet can leave the machine.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "../pose2.hpp"
#include "../process.hpp"

namespace fa_ros2_test {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using fa_test::Pose2;

/// builtin_interfaces/Time.
struct Stamp {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
  double seconds() const { return sec + 1e-9 * nanosec; }
  bool operator<(const Stamp& o) const { return sec < o.sec || (sec == o.sec && nanosec < o.nanosec); }
};
/// The system clock as ROS 2 nodes stamp with it (rclcpp's now() without sim time).
Stamp stampNow(double offset = 0.0);

/// geometry_msgs/Pose.
struct Pose3 {
  double x = 0, y = 0, z = 0;
  double qx = 0, qy = 0, qz = 0, qw = 1;
  double yaw() const { return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz)); }
};
Pose3 pose3(const Pose2& p, double z = 0.0);

struct Transform {
  std::string parent, child;
  Stamp stamp;
  Pose3 pose;  ///< translation and rotation
};

struct Grid {
  std::string frame = "map";
  Stamp stamp, load_time;
  float resolution = 0.05f;
  std::uint32_t width = 0, height = 0;
  Pose3 origin;
  std::vector<std::int8_t> data;
};
/// fa_test::roomCells as an OccupancyGrid, origin at (-cells * res / 2, -cells * res / 2).
Grid roomGrid(int cells = 240, double resolution = 0.05);

struct GoalSeen {
  Stamp stamp;
  std::string frame;
  Pose3 pose;
  double received = 0.0;  ///< system time of arrival, s
};

/// The fields of a visualization_msgs/Marker the tests check (every field travels: a layout error would
/// fail to decode the whole array).
struct MarkerSeen {
  std::string frame, ns, text;
  int id = 0, type = 0, action = 0;
  Pose3 pose;
  double scale_x = 0, lifetime = 0;
  std::vector<std::pair<double, double>> points;
  float r = 0, g = 0, b = 0, a = 0;
};

/// The ROS 2 topics of a peer (fully qualified names, as in `ros2 topic list`); "" = not used.
struct PeerTopics {
  std::string tf = "/tf", tf_static = "/tf_static", person = "/person_pose", people = "/people", map = "/map";
  std::string goal = "/goal_pose", start_goal;
  std::string tree = "/fa_bridge/tree", people_markers = "/fa_bridge/people", state = "/fa_bridge/state";
  std::string select_target = "/fa_bridge/select_target", select_point = "/fa_bridge/select_target_point";
  std::string odom, clock;  ///< nav_msgs/Odometry and rosgraph_msgs/Clock (a simulator's /clock)
};

/// What the peer received.
struct Seen {
  std::vector<GoalSeen> goals, start_goals;
  std::vector<std::string> states;
  std::vector<std::vector<MarkerSeen>> trees, people;
};

/// A ROS 2 robot on one DDS vendor, with the QoS ROS 2 nodes use: tf2_ros's broadcasters (/tf keep last 100,
/// /tf_static latched), map_server's latched /map, a tracker's QoS(10) poses; goal, markers and state read
/// with QoS(10) (the state transient local, as `ros2 topic echo` matches a latched publisher); /clock best
/// effort, as rclcpp's ClockQoS.
class Peer {
 public:
  virtual ~Peer() = default;
  virtual std::string vendor() const = 0;
  virtual void sendTf(const std::vector<Transform>& transforms) = 0;
  virtual void sendTfStatic(const std::vector<Transform>& transforms) = 0;
  virtual void sendPerson(const Stamp& stamp, const std::string& frame, const Pose3& pose) = 0;
  virtual void sendPeople(const Stamp& stamp, const std::string& frame, const std::vector<Pose3>& poses) = 0;
  virtual void sendMap(const Grid& grid) = 0;
  virtual void sendSelectTarget(const std::string& id) = 0;
  virtual void sendSelectPoint(const Stamp& stamp, const std::string& frame, double x, double y) = 0;
  virtual void sendOdom(const Stamp& stamp, const std::string& frame, const Pose3& pose) = 0;
  virtual void sendClock(const Stamp& stamp) = 0;
  /// How many remote endpoints the peer's endpoint on `topic` has matched (a writer's readers, a reader's
  /// writers).
  virtual int matched(const std::string& topic) = 0;

  Seen seen() {
    std::lock_guard l(mutex_);
    return seen_;
  }

 protected:
  std::mutex mutex_;  // guards seen_ (the vendor's listener threads write it)
  Seen seen_;
};

/// The peer of this test executable's vendor (peer_fastdds.cpp or peer_cyclone.cpp), on DDS domain
/// `domain`, discovering by unicast on 127.0.0.1 only.
std::unique_ptr<Peer> makePeer(int domain, const PeerTopics& topics);

/// Moves this test process into a network namespace of its own with only loopback, up (unshare(2) as root),
/// and checks that nothing else is there. Returns what went wrong ("" = done); main() then fails the run:
/// a DDS test outside such a namespace would send discovery packets out of the machine's interfaces.
std::string enterLoopbackNamespace();

/// The temp folder and the loopback-only Cyclone configuration (CYCLONEDDS_URI) of this test process, made
/// once its namespace exists (main() in ros2_rig.cpp registers it).
class NetnsEnvironment : public ::testing::Environment {
 public:
  void SetUp() override;
  void TearDown() override;  ///< removes the temp folder unless a test failed (every process's log is in it)
  static const std::filesystem::path& dir();            ///< this process's temp folder
  static const std::filesystem::path& cycloneConfig();  ///< the loopback-only CYCLONEDDS_URI file
};

/// One test's fa-server and `fa-bridge --adapter ros2`, on a DDS domain of its own.
class Rig {
 public:
  explicit Rig(const std::string& name);
  ~Rig();
  int domain() const { return domain_; }
  /// A domain no other rig of this process uses. DDSI keeps domains apart by port alone (no domain id is
  /// checked in discovery), so every domain here keeps its ports (7400 + 250 d + at most 75) below Linux's
  /// ephemeral range (32768 up): a socket some DDS library bound to port 0 there can take another domain's
  /// well-known port, and that domain's participants then discover ours.
  int strangerDomain() const { return domain_ + 50; }
  fa_test::Server& server() { return *server_; }
  const std::filesystem::path& dir() const { return dir_; }

  /// fa-server (maps in a temp folder) with `server_args`, then fa-bridge with `args` (after --adapter
  /// ros2 --server URL) and ROS_DOMAIN_ID = domain().
  void start(const std::vector<std::string>& args, const std::vector<std::string>& server_args = {});
  void stopBridge();
  bool bridgeRunning() { return bridge_.running(); }
  std::optional<int> bridgeExit() { return bridge_.stop(SIGTERM); }
  std::string bridgeLog() const { return fa_test::readFile(dir_ / "bridge.err"); }

  /// Calls `step` every 50 ms (the robot's 20 Hz) until `done` or the timeout; false on timeout.
  static bool runUntil(const std::function<void()>& step, const std::function<bool()>& done,
                       std::chrono::milliseconds timeout);
  /// Waits until `peer` has matched the bridge on every topic in `topics`.
  void waitMatched(Peer& peer, const std::vector<std::string>& topics);

 private:
  std::string name_;
  std::filesystem::path dir_;
  int domain_;
  std::unique_ptr<fa_test::Server> server_;
  fa_test::Child bridge_;
};

}  // namespace fa_ros2_test
