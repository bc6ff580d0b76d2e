// The IDL in clients/bridge/idl against a second transcription of the ROS 2 message definitions: each sample
// as Fast DDS serializes it (types generated from that IDL) must equal the bytes written here by hand, field
// by field in the order of the .msg files (ros2/common_interfaces, ros2/geometry2, ros2/rcl_interfaces,
// Humble = Jazzy for these), XCDR1 little endian. Both peers of the interoperability tests use the same
// IDL, so a field missing from it would pass those; it would not pass this.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

#include "geometry_msgsPubSubTypes.h"
#include "nav_msgsPubSubTypes.h"
#include "rosgraph_msgsPubSubTypes.h"
#include "std_msgsPubSubTypes.h"
#include "tf2_msgsPubSubTypes.h"
#include "visualization_msgsPubSubTypes.h"

namespace {

namespace gm = geometry_msgs::msg::dds_;

/// XCDR1, little endian: the encapsulation header, then each primitive aligned to its size (at most 8)
/// counted from after the header; strings as uint32 length with the NUL, the bytes, the NUL; sequences as
/// a uint32 count, then the elements; fixed arrays without a count.
class Cdr {
 public:
  template <class T>
  Cdr& put(T v) {
    align(sizeof(T));
    const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
    bytes_.insert(bytes_.end(), p, p + sizeof(T));
    return *this;
  }
  Cdr& str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size() + 1));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
    return *this;
  }
  Cdr& time(std::int32_t sec, std::uint32_t nsec) { return put(sec).put(nsec); }
  Cdr& header(std::int32_t sec, std::uint32_t nsec, const std::string& frame) {
    return time(sec, nsec).str(frame);
  }
  Cdr& doubles(std::initializer_list<double> v) {
    for (double d : v) put(d);
    return *this;
  }
  std::vector<std::uint8_t> bytes() const {
    std::vector<std::uint8_t> out(4 + bytes_.size(), 0);
    out[1] = 0x01;  // 00 01 00 00: CDR_LE, no options
    std::copy(bytes_.begin(), bytes_.end(), out.begin() + 4);
    return out;
  }

 private:
  void align(std::size_t n) {
    while (bytes_.size() % n) bytes_.push_back(0);
  }
  std::vector<std::uint8_t> bytes_;
};

template <class PubSub, class T>
std::vector<std::uint8_t> fastdds(T& sample) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return {payload.data, payload.data + payload.length};
}

// Up to 3 bytes of trailing padding to a multiple of 4 are not part of the data (Cyclone pads so and says so
// in the header's options); anything more is a field too many.
void expectSame(std::vector<std::uint8_t> got, std::vector<std::uint8_t> want) {
  const bool padded =
      got.size() > want.size() && got.size() - want.size() < 4 && got.size() % 4 == 0 &&
      std::all_of(got.begin() + static_cast<long>(want.size()), got.end(), [](auto b) { return b == 0; });
  if (padded) got.resize(want.size());
  EXPECT_EQ(got, want);
}

std_msgs::msg::dds_::Header_ header(std::int32_t sec, std::uint32_t nsec, const std::string& frame) {
  std_msgs::msg::dds_::Header_ h;
  h.stamp().sec(sec);
  h.stamp().nanosec(nsec);
  h.frame_id(frame);
  return h;
}

gm::Pose_ pose(double x, double y, double z, double qx, double qy, double qz, double qw) {
  gm::Pose_ p;
  p.position().x(x);
  p.position().y(y);
  p.position().z(z);
  p.orientation().x(qx);
  p.orientation().y(qy);
  p.orientation().z(qz);
  p.orientation().w(qw);
  return p;
}

TEST(WireFormat, PoseStampedIsTheMeasured76Bytes) {
  gm::PoseStamped_ m;
  m.header(header(1700000000, 5, "map"));
  m.pose(pose(1, 2, 0, 0, 0, 0, 1));
  const auto got = fastdds<gm::PoseStamped_PubSubType>(m);
  // /work/shared/notes/ros2-dds.md: 76 bytes, x at body offset 16.
  ASSERT_EQ(got.size(), 76u);
  double x = 0;
  std::memcpy(&x, got.data() + 4 + 16, sizeof x);
  EXPECT_EQ(x, 1.0);
  expectSame(got, Cdr().header(1700000000, 5, "map").doubles({1, 2, 0, 0, 0, 0, 1}).bytes());
}

TEST(WireFormat, TfMessagePoseArrayOdometryAndClock) {
  tf2_msgs::msg::dds_::TFMessage_ tf;
  for (int i = 0; i < 2; ++i) {
    gm::TransformStamped_ t;
    t.header(header(10 + i, 20, "odom"));
    t.child_frame_id("base_link");
    t.transform().translation().x(0.5 + i);
    t.transform().rotation().w(1.0);
    tf.transforms().push_back(t);
  }
  Cdr want;
  want.put<std::uint32_t>(2);
  for (int i = 0; i < 2; ++i)
    want.header(10 + i, 20, "odom").str("base_link").doubles({0.5 + i, 0, 0, 0, 0, 0, 1});
  expectSame(fastdds<tf2_msgs::msg::dds_::TFMessage_PubSubType>(tf), want.bytes());

  gm::PoseArray_ pa;
  pa.header(header(3, 4, "laser"));
  pa.poses().push_back(pose(1, 2, 3, 0, 0, 0, 0));
  expectSame(fastdds<gm::PoseArray_PubSubType>(pa),
             Cdr().header(3, 4, "laser").put<std::uint32_t>(1).doubles({1, 2, 3, 0, 0, 0, 0}).bytes());

  // nav_msgs/Odometry: header, child_frame_id, PoseWithCovariance (pose, float64[36]), TwistWithCovariance.
  nav_msgs::msg::dds_::Odometry_ od;
  od.header(header(5, 6, "map"));
  od.child_frame_id("base_link");
  od.pose().pose(pose(1, 2, 0, 0, 0, 0, 1));
  od.pose().covariance()[0] = 0.25;
  od.twist().twist().linear().x(0.5);
  od.twist().covariance()[35] = 0.75;
  Cdr wo;
  wo.header(5, 6, "map").str("base_link").doubles({1, 2, 0, 0, 0, 0, 1}).put(0.25);
  for (int i = 1; i < 36; ++i) wo.put(0.0);
  wo.doubles({0.5, 0, 0, 0, 0, 0});
  for (int i = 0; i < 35; ++i) wo.put(0.0);
  wo.put(0.75);
  expectSame(fastdds<nav_msgs::msg::dds_::Odometry_PubSubType>(od), wo.bytes());

  rosgraph_msgs::msg::dds_::Clock_ c;
  c.clock().sec(1000);
  c.clock().nanosec(7);
  expectSame(fastdds<rosgraph_msgs::msg::dds_::Clock_PubSubType>(c), Cdr().time(1000, 7).bytes());
}

TEST(WireFormat, OccupancyGridAndString) {
  nav_msgs::msg::dds_::OccupancyGrid_ g;
  g.header(header(7, 8, "map"));
  g.info().map_load_time().sec(9);
  g.info().map_load_time().nanosec(10);
  g.info().resolution(0.05f);
  g.info().width(3);
  g.info().height(2);
  g.info().origin(pose(-1, -2, 0, 0, 0, 0, 1));
  g.data({-1, 0, 100, 50, 0, -1});
  Cdr want;
  want.header(7, 8, "map").time(9, 10).put(0.05f).put<std::uint32_t>(3).put<std::uint32_t>(2);
  want.doubles({-1, -2, 0, 0, 0, 0, 1}).put<std::uint32_t>(6);
  for (std::int8_t v : {-1, 0, 100, 50, 0, -1}) want.put(v);
  expectSame(fastdds<nav_msgs::msg::dds_::OccupancyGrid_PubSubType>(g), want.bytes());

  std_msgs::msg::dds_::String_ s;
  s.data("following (track p2, 1 other in view)");
  expectSame(fastdds<std_msgs::msg::dds_::String_PubSubType>(s),
             Cdr().str("following (track p2, 1 other in view)").bytes());
}

TEST(WireFormat, MarkerArrayInTheHumbleJazzyLayout) {
  namespace vm = visualization_msgs::msg::dds_;
  vm::Marker_ m;
  m.header(header(11, 12, "map"));
  m.ns("edges_ok");
  m.id(3);
  m.type(5);
  m.action(0);
  m.pose(pose(1, 2, 3, 0, 0, 0.5, 0.5));
  m.scale().x(0.02);
  m.scale().y(0.03);
  m.scale().z(0.04);
  m.color().r(0.6f);
  m.color().g(0.7f);
  m.color().b(0.8f);
  m.color().a(0.9f);
  m.lifetime().sec(1);
  m.lifetime().nanosec(500000000);
  m.frame_locked(true);
  gm::Point_ p;
  p.x(4);
  p.y(5);
  p.z(6);
  m.points({p, p});
  std_msgs::msg::dds_::ColorRGBA_ c;
  c.r(1);
  c.a(1);
  m.colors({c});
  m.texture_resource("tex");
  m.texture().header(header(13, 14, "cam"));
  m.texture().format("png");
  m.texture().data({1, 2, 3});
  vm::UVCoordinate_ uv;
  uv.u(0.25f);
  uv.v(0.75f);
  m.uv_coordinates({uv});
  m.text("followed (p2)");
  m.mesh_resource("mesh");
  m.mesh_file().filename("file.dae");
  m.mesh_file().data({9});
  m.mesh_use_embedded_materials(true);
  vm::MarkerArray_ a;
  a.markers({m});

  // visualization_msgs/Marker.msg, in order.
  Cdr w;
  w.put<std::uint32_t>(1);                                           // markers[]
  w.header(11, 12, "map").str("edges_ok");                           // header, ns
  w.put<std::int32_t>(3).put<std::int32_t>(5).put<std::int32_t>(0);  // id, type, action
  w.doubles({1, 2, 3, 0, 0, 0.5, 0.5});                              // pose
  w.doubles({0.02, 0.03, 0.04});                                     // scale
  w.put(0.6f).put(0.7f).put(0.8f).put(0.9f);                         // color
  w.put<std::int32_t>(1).put<std::uint32_t>(500000000);              // lifetime
  w.put<std::uint8_t>(1);                                            // frame_locked
  w.put<std::uint32_t>(2).doubles({4, 5, 6, 4, 5, 6});               // points[]
  w.put<std::uint32_t>(1).put(1.0f).put(0.0f).put(0.0f).put(1.0f);   // colors[]
  w.str("tex");                                                      // texture_resource
  w.header(13, 14, "cam").str("png").put<std::uint32_t>(3);          // texture: header, format, data[]
  for (std::uint8_t v : {1, 2, 3}) w.put(v);
  w.put<std::uint32_t>(1).put(0.25f).put(0.75f);                 // uv_coordinates[]
  w.str("followed (p2)").str("mesh");                            // text, mesh_resource
  w.str("file.dae").put<std::uint32_t>(1).put<std::uint8_t>(9);  // mesh_file: filename, data[]
  w.put<std::uint8_t>(1);                                        // mesh_use_embedded_materials
  expectSame(fastdds<vm::MarkerArray_PubSubType>(a), w.bytes());
}

}  // namespace
