// TfBuffer: the tf2 semantics the ROS 2 mode relies on, with exact numbers: chains through a common ancestor,
// interpolation between samples, the newest common time, static edges, extrapolation and refusals.
#include <gtest/gtest.h>

#include <cmath>

#include "followahead/bridge/tf_buffer.hpp"

namespace {

using namespace followahead::bridge;
constexpr std::int64_t kSec = 1000000000;

StampedTransform planar(const std::string& parent, const std::string& child, double t, double x, double y,
                        double yaw, double z = 0.0) {
  StampedTransform s;
  s.parent = parent;
  s.child = child;
  s.stamp_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
  s.transform.translation = {x, y, z};
  s.transform.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return s;
}

TEST(TfBuffer, ComposesAChainAndInvertsTheOtherSide) {
  TfBuffer tf;
  ASSERT_EQ(tf.add(planar("map", "odom", 10.0, 1.0, 0.5, 0.3), false), "");
  ASSERT_EQ(tf.add(planar("odom", "base_link", 10.0, 0.8, -0.2, 0.4), false), "");
  ASSERT_EQ(tf.add(planar("base_link", "camera", 0.0, -0.1, 0.0, M_PI, 1.2), true), "");
  const TfLookup r = tf.lookup("map", "base_link", 10 * kSec);
  ASSERT_TRUE(r) << r.message;
  // map <- odom <- base_link by hand.
  const double c = std::cos(0.3), s = std::sin(0.3);
  EXPECT_NEAR(r.transform.translation.x(), 1.0 + c * 0.8 - s * -0.2, 1e-12);
  EXPECT_NEAR(r.transform.translation.y(), 0.5 + s * 0.8 + c * -0.2, 1e-12);
  EXPECT_NEAR(r.transform.yaw(), 0.7, 1e-12);
  // A point 1.3 m in front of the backward camera, seen from the map, and back.
  const TfLookup cam = tf.lookup("map", "camera", 10 * kSec);
  ASSERT_TRUE(cam);
  const Eigen::Vector3d p = cam.transform.apply({1.3, 0.0, 0.0});
  const Eigen::Vector3d want = r.transform.apply({-0.1 - 1.3, 0.0, 1.2});
  EXPECT_NEAR((p - want).norm(), 0.0, 1e-12);
  const TfLookup back = tf.lookup("camera", "map", 10 * kSec);
  ASSERT_TRUE(back);
  EXPECT_NEAR((back.transform.apply(p) - Eigen::Vector3d(1.3, 0, 0)).norm(), 0.0, 1e-12);
  // Between two leaves of one parent: base_link and another child of odom.
  ASSERT_EQ(tf.add(planar("odom", "dock", 10.0, 2.0, 0.0, 0.0), false), "");
  const TfLookup sib = tf.lookup("base_link", "dock", 10 * kSec);
  ASSERT_TRUE(sib);
  const Eigen::Vector3d in_base = sib.transform.apply({0, 0, 0});
  const Eigen::Vector3d dock_in_odom(2.0, 0.0, 0.0), base_in_odom(0.8, -0.2, 0.0);
  const Eigen::Vector3d d = dock_in_odom - base_in_odom;
  EXPECT_NEAR(in_base.x(), std::cos(0.4) * d.x() + std::sin(0.4) * d.y(), 1e-12);
  EXPECT_NEAR(in_base.y(), -std::sin(0.4) * d.x() + std::cos(0.4) * d.y(), 1e-12);
}

TEST(TfBuffer, InterpolatesBetweenSamplesAndRefusesToExtrapolate) {
  TfBuffer tf;
  tf.add(planar("odom", "base_link", 1.0, 0.0, 0.0, 0.0), false);
  tf.add(planar("odom", "base_link", 2.0, 1.0, 2.0, 1.0), false);
  const TfLookup mid = tf.lookup("odom", "base_link", 1 * kSec + kSec / 4);
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid.transform.translation.x(), 0.25, 1e-12);
  EXPECT_NEAR(mid.transform.translation.y(), 0.5, 1e-12);
  EXPECT_NEAR(mid.transform.yaw(), 0.25, 1e-12);  // slerp about one axis is linear in the angle
  EXPECT_EQ(mid.stamp_ns, 1 * kSec + kSec / 4);
  const TfLookup future = tf.lookup("odom", "base_link", 2 * kSec + 1);
  EXPECT_EQ(future.error, TfError::ExtrapolationFuture);
  EXPECT_EQ(future.limit_ns, 2 * kSec);
  EXPECT_NE(future.message.find("extrapolation into the future"), std::string::npos) << future.message;
  EXPECT_EQ(tf.lookup("odom", "base_link", kSec - 1).error, TfError::ExtrapolationPast);
  // Exactly at a sample: that sample, no interpolation.
  EXPECT_NEAR(tf.lookup("odom", "base_link", 2 * kSec).transform.translation.y(), 2.0, 1e-15);
}

TEST(TfBuffer, TheNewestCommonTimeIsTheOldestEdgesNewest) {
  TfBuffer tf;
  // amcl's map -> odom dated 0.1 s ahead; odometry lags behind it.
  for (double t : {1.0, 1.5, 2.0}) tf.add(planar("map", "odom", t + 0.1, t, 0.0, 0.0), false);
  for (double t : {1.0, 1.5}) tf.add(planar("odom", "base_link", t, 0.0, t, 0.0), false);
  tf.add(planar("base_link", "laser", 0.0, 0.2, 0.0, 0.0), true);
  const TfLookup r = tf.lookup("map", "laser");
  ASSERT_TRUE(r) << r.message;
  EXPECT_EQ(r.stamp_ns, 1 * kSec + kSec / 2);                 // odometry's newest
  EXPECT_NEAR(r.transform.translation.x(), 1.4 + 0.2, 1e-9);  // map -> odom interpolated at 1.5
  EXPECT_NEAR(r.transform.translation.y(), 1.5, 1e-12);
  // Only static edges: stamp 0 (holds at any time).
  EXPECT_EQ(tf.lookup("base_link", "laser").stamp_ns, 0);
  EXPECT_TRUE(tf.lookup("base_link", "laser", 123 * kSec));
}

TEST(TfBuffer, UnknownAndUnconnectedFramesAndLoopsAreErrors) {
  TfBuffer tf;
  tf.add(planar("map", "odom", 1.0, 0, 0, 0), false);
  tf.add(planar("world", "other", 1.0, 0, 0, 0), false);
  EXPECT_EQ(tf.lookup("map", "nowhere").error, TfError::UnknownFrame);
  EXPECT_EQ(tf.lookup("map", "other").error, TfError::NotConnected);
  EXPECT_TRUE(tf.lookup("nowhere", "nowhere")) << "the same frame twice is the identity";
  tf.add(planar("odom", "a", 1.0, 0, 0, 0), false);
  tf.add(planar("a", "odom", 1.0, 0, 0, 0), false);  // odom's parent is now a: a -> odom -> a -> ...
  EXPECT_EQ(tf.lookup("map", "a").error, TfError::Loop);
  EXPECT_TRUE(tf.hasFrame("/map")) << "a leading slash is dropped, as tf2 does";
}

TEST(TfBuffer, RefusesBrokenSamplesAndKeepsTheCacheTime) {
  TfBuffer tf(10.0);
  EXPECT_NE(tf.add(planar("map", "", 1.0, 0, 0, 0), false), "");
  EXPECT_NE(tf.add(planar("map", "map", 1.0, 0, 0, 0), false), "");
  EXPECT_NE(tf.add(planar("map", "odom", 1.0, std::nan(""), 0, 0), false), "");
  auto q = planar("map", "odom", 1.0, 0, 0, 0);
  q.transform.rotation = Eigen::Quaterniond(0.5, 0, 0, 0.5);  // norm 0.71
  EXPECT_NE(tf.add(q, false).find("not normalised"), std::string::npos);
  EXPECT_NE(tf.add(planar("map", "odom", 0.0, 0, 0, 0), false), "") << "a dynamic transform needs a stamp";
  EXPECT_FALSE(tf.hasFrame("odom"));
  for (int i = 0; i <= 30; ++i) tf.add(planar("map", "odom", 1.0 + i, i, 0, 0), false);
  EXPECT_EQ(tf.lookup("map", "odom", 20 * kSec).error, TfError::ExtrapolationPast) << "older than 10 s: gone";
  EXPECT_TRUE(tf.lookup("map", "odom", 22 * kSec));
  EXPECT_NE(tf.add(planar("map", "odom", 5.0, 0, 0, 0), false), "") << "a sample older than the cache";
  // A new parent starts the child's history over.
  tf.add(planar("world", "odom", 40.0, 7, 0, 0), false);
  EXPECT_EQ(tf.lookup("map", "odom", 31 * kSec).error, TfError::NotConnected);
  EXPECT_NEAR(tf.lookup("world", "odom").transform.translation.x(), 7.0, 1e-12);
}

}  // namespace
