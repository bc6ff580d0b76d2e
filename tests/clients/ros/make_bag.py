#!/usr/bin/python3
"""Writes the bag of a robot standing in a room with a person behind it, as `rosbag record` would, for the
replay tests: /tf (an amcl-style map -> odom, odometry's odom -> base_link, 20 Hz), /tf_static (a backward
camera), <ns>/odom, <ns>/person_pose (the person in the camera's frame), <ns>/people (a PoseArray with one
more person far away) and a latched <ns>/map. Usage: make_bag.py OUT.bag NS SECONDS"""
import math
import sys

import rosbag
import rospy
from geometry_msgs.msg import Pose, PoseArray, PoseStamped, TransformStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from tf2_msgs.msg import TFMessage


def quat(yaw):
    p = Pose()
    p.orientation.z, p.orientation.w = math.sin(yaw / 2), math.cos(yaw / 2)
    return p.orientation


def tf(stamp, parent, child, x, y, yaw, z=0.0):
    t = TransformStamped()
    t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
    t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
    t.transform.rotation = quat(yaw)
    return t


def room(frame, stamp, cells=240, res=0.05):
    m = OccupancyGrid()
    m.header.frame_id, m.header.stamp = frame, stamp
    m.info.map_load_time = stamp
    m.info.resolution, m.info.width, m.info.height = res, cells, cells
    m.info.origin.position.x = m.info.origin.position.y = -0.5 * cells * res
    m.info.origin.orientation.w = 1.0
    data = []
    for r in range(cells):
        for c in range(cells):
            x = m.info.origin.position.x + (c + 0.5) * res
            y = m.info.origin.position.y + (r + 0.5) * res
            border = r < 2 or c < 2 or r >= cells - 2 or c >= cells - 2
            pillar = abs(x - 4.0) < 0.4 and abs(y - 1.0) < 0.4
            data.append(100 if border or pillar else 0)
    m.data = data
    return m


def main():
    out, ns, seconds = sys.argv[1], sys.argv[2].strip("/"), float(sys.argv[3])
    f = lambda name: ns + "_" + name
    t0 = rospy.Time(1000.0)

    def latched(topic, msg):  # what rosbag record stores for a latched publisher
        return {"topic": topic, "type": msg._type, "md5sum": msg._md5sum, "message_definition": msg._full_text,
                "latching": "1"}

    with rosbag.Bag(out, "w") as bag:
        static = TFMessage([tf(t0, f("base_link"), f("camera"), -0.1, 0.0, math.pi, 1.2)])
        bag.write("/tf_static", static, t0, connection_header=latched("/tf_static", static))
        grid = room(f("map"), t0)
        bag.write("/%s/map" % ns, grid, t0, connection_header=latched("/%s/map" % ns, grid))
        steps = int(seconds * 20)
        for i in range(steps + 1):
            t = t0 + rospy.Duration(0.05 * i)
            bag.write("/tf", TFMessage([tf(t + rospy.Duration(0.1), f("map"), f("odom"), 1.0, 0.5, 0.3),
                                        tf(t, f("odom"), f("base_link"), 0.8, -0.2, 0.4)]), t)
            o = Odometry()
            o.header.stamp, o.header.frame_id, o.child_frame_id = t, f("odom"), f("base_link")
            o.pose.pose.position.x, o.pose.pose.position.y = 0.8, -0.2
            o.pose.pose.orientation = quat(0.4)
            bag.write("/%s/odom" % ns, o, t)
            # The tracker's messages arrive a little after their stamps (and after the tf of that time).
            arrive = t + rospy.Duration(0.02)
            p = PoseStamped()
            p.header.stamp, p.header.frame_id = t, f("camera")
            p.pose.position.x, p.pose.position.y, p.pose.position.z = 1.3, 0.1, -0.3
            p.pose.orientation = quat(math.pi)
            bag.write("/%s/person_pose" % ns, p, arrive)
            a = PoseArray()
            a.header.stamp, a.header.frame_id = t, f("camera")
            far = Pose()
            far.position.x, far.position.y = 4.0, -3.0
            a.poses = [far]
            bag.write("/%s/people" % ns, a, arrive)


if __name__ == "__main__":
    main()
