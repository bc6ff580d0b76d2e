#include "ros_rig.hpp"

#include "../room_map.hpp"

namespace fa_ros_test {

namespace {
std::filesystem::path g_dir;
}

const std::filesystem::path& RosEnvironment::dir() { return g_dir; }

void RosEnvironment::SetUp() {
  g_dir = fa_test::tempDir("bridge-ros");
  const int port = fa_test::freePort();
  const std::string uri = "http://127.0.0.1:" + std::to_string(port);
  ::setenv("ROS_HOME", g_dir.c_str(), 1);
  ::setenv("ROS_LOG_DIR", (g_dir / "log").c_str(), 1);
  ::setenv("ROS_MASTER_URI", uri.c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::unsetenv("ROS_HOSTNAME");
  master_.start({"/usr/bin/rosmaster", "--core", "-p", std::to_string(port)}, g_dir / "master.err");
  int argc = 1;
  char name[] = "bridge_ros_test";
  char* argv[] = {name, nullptr};
  ros::init(argc, argv, "fa_bridge_test_driver", ros::init_options::NoSigintHandler);
  const auto until = Clock::now() + 10s;
  while (!ros::master::check()) {
    if (Clock::now() > until)
      throw std::runtime_error("rosmaster did not come up: " + fa_test::readFile(g_dir / "master.err"));
    std::this_thread::sleep_for(50ms);
  }
  spinner_ = std::make_unique<ros::AsyncSpinner>(2);
  spinner_->start();
}

void RosEnvironment::TearDown() {
  spinner_->stop();
  ros::shutdown();
  master_.stop(SIGTERM);
  // Kept after a failure: every process's log is in there.
  if (!::testing::UnitTest::GetInstance()->Failed()) std::filesystem::remove_all(g_dir);
}

nav_msgs::OccupancyGrid roomMap(const std::string& frame, int cells, double resolution) {
  nav_msgs::OccupancyGrid m;
  m.header.frame_id = frame;
  m.header.stamp = ros::Time::now();
  m.info.map_load_time = m.header.stamp;
  m.info.resolution = static_cast<float>(resolution);
  m.info.width = m.info.height = static_cast<std::uint32_t>(cells);
  m.info.origin.position.x = m.info.origin.position.y = -0.5 * cells * resolution;
  m.info.origin.orientation.w = 1.0;
  m.data = fa_test::roomCells(cells, resolution);
  return m;
}

Rig::Rig(const std::string& name) : name_(name), dir_(RosEnvironment::dir() / name), nh_("/" + name) {
  std::filesystem::create_directories(dir_ / "maps");
  auto rec = [this](auto& field) {
    return [this, &field](const auto& m) {
      std::lock_guard l(mutex_);
      field.push_back(*m);
    };
  };
  subs_.push_back(nh_.subscribe<geometry_msgs::PoseStamped>("move_base_simple/goal", 50, rec(seen_.goals)));
  subs_.push_back(nh_.subscribe<visualization_msgs::MarkerArray>("fa_bridge/tree", 50, rec(seen_.trees)));
  subs_.push_back(nh_.subscribe<visualization_msgs::MarkerArray>("fa_bridge/people", 50, rec(seen_.people)));
  subs_.push_back(
      nh_.subscribe<std_msgs::String>("fa_bridge/state", 50, [this](const std_msgs::StringConstPtr& s) {
        std::lock_guard l(mutex_);
        seen_.states.push_back(s->data);
      }));
  subs_.push_back(nh_.subscribe<actionlib_msgs::GoalID>("move_base/cancel", 50, [this](const auto&) {
    std::lock_guard l(mutex_);
    ++seen_.cancels;
  }));
}

Rig::~Rig() {
  stopBridge();
  for (auto& s : statics_) s->stop(SIGINT);
  if (server_) server_->stop();
}

void Rig::start(const std::map<std::string, std::string>& params, const std::vector<std::string>& flags,
                const std::vector<std::string>& server_args) {
  server_ = std::make_unique<fa_test::Server>(dir_);
  server_->start(0, (dir_ / "maps").string(), server_args);
  std::map<std::string, std::string> all = {{"server", server_->url()},
                                            {"map_frame", frame("map")},
                                            {"base_frame", frame("base_link")},
                                            {"write_token_file", server_->tokenFile()}};
  for (const auto& [k, v] : params) all[k] = v;
  std::vector<std::string> argv = {std::string(FA_BINARY_DIR) + "/clients/fa-bridge", "--adapter", "ros",
                                   "__ns:=/" + name_};
  for (const auto& [k, v] : all) argv.push_back("_" + k + ":=" + v);
  argv.insert(argv.end(), flags.begin(), flags.end());
  bridge_.start(argv, dir_ / "bridge.err");
}

void Rig::waitConnected(const std::vector<ros::Publisher*>& pubs) {
  const auto until = Clock::now() + 15s;
  auto connected = [&] {
    for (auto* p : pubs) {
      if (p->getNumSubscribers() == 0) return false;
    }
    for (auto& s : subs_) {
      if (s.getTopic().find("cancel") == std::string::npos && s.getNumPublishers() == 0) return false;
    }
    return true;
  };
  while (!connected()) {
    ASSERT_TRUE(bridgeRunning()) << bridgeLog();
    ASSERT_LT(Clock::now(), until) << "fa-bridge never connected: " << bridgeLog();
    std::this_thread::sleep_for(20ms);
  }
}

bool Rig::runUntil(const std::function<void()>& step, const std::function<bool(const Seen&)>& done,
                   std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  while (Clock::now() < until) {
    if (step) step();
    std::this_thread::sleep_for(50ms);
    std::lock_guard l(mutex_);
    if (done(seen_)) return true;
  }
  return false;
}

std::string Rig::state() {
  std::lock_guard l(mutex_);
  return seen_.states.empty() ? std::string() : seen_.states.back();
}

Seen Rig::seen() {
  std::lock_guard l(mutex_);
  return seen_;
}

void Rig::staticTransform(const std::string& parent, const std::string& child, double x, double y, double z,
                          double yaw) {
  auto c = std::make_unique<fa_test::Child>();
  c->start(
      {"/usr/lib/tf2_ros/static_transform_publisher", std::to_string(x), std::to_string(y), std::to_string(z),
       std::to_string(yaw), "0", "0", parent, child, "__name:=" + name_ + "_static_" + child},
      dir_ / ("static_" + child + ".err"));
  statics_.push_back(std::move(c));
}

void Rig::sendTransform(const std::string& parent, const std::string& child, const Pose2& p,
                        const ros::Time& stamp) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = parent;
  t.child_frame_id = child;
  t.transform.translation.x = p.x;
  t.transform.translation.y = p.y;
  t.transform.rotation = yawQuat(p.yaw);
  broadcaster_.sendTransform(t);
}

void Rig::stopBridge() {
  bridge_.stop(SIGINT);
  launch_.stop(SIGINT, 10s);  // roslaunch stops its nodes first
}

void Rig::launch(const std::vector<std::string>& args) {
  server_ = std::make_unique<fa_test::Server>(dir_);
  server_->start(0, (dir_ / "maps").string());
  std::vector<std::string> argv = {"/usr/bin/roslaunch", "--screen"};
  argv.insert(argv.end(), args.begin(), args.end());
  for (auto& a : argv) {
    const auto at = a.find("$SERVER");
    if (at != std::string::npos) a.replace(at, 7, server_->url());
    const auto tok = a.find("$TOKEN");
    if (tok != std::string::npos) a.replace(tok, 6, server_->tokenFile());
  }
  launched_ = true;
  launch_.start(argv, dir_ / "bridge.err", false,
                {{"ROS_NAMESPACE", "/" + name_}, {"ROS_PACKAGE_PATH", std::string(FA_BINARY_DIR) + "/ros"}});
}

}  // namespace fa_ros_test
