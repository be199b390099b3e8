#!/usr/bin/env python3
"""rostest: three rovers from ~robots, each with its own namespace, frames
and commands (multi_rover.test)."""
import math
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from wait_util import wait_for

ROVERS = {"alpha": (-4.0, -4.0), "beta": (4.0, 4.0), "gamma": (4.0, -4.0)}


class MultiRoverTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("multi_rover_test")
        cls.truth = {}
        cls.subs = [rospy.Subscriber("/%s/ground_truth" % n, Odometry, cls._store, callback_args=n) for n in ROVERS]
        cls.tf = tf2_ros.Buffer()
        cls.listener = tf2_ros.TransformListener(cls.tf)
        end = time.monotonic() + 60
        while len(cls.truth) < len(ROVERS) and time.monotonic() < end:
            time.sleep(0.05)

    @classmethod
    def _store(cls, msg, name):
        cls.truth[name] = msg

    def test_1_start_poses_and_frames(self):
        self.assertEqual(sorted(self.truth), sorted(ROVERS))
        for name, (x, y) in ROVERS.items():
            p = self.truth[name].pose.pose.position
            self.assertAlmostEqual(p.x, x, delta=1e-6)
            self.assertAlmostEqual(p.y, y, delta=1e-6)
            self.assertEqual(self.truth[name].child_frame_id, name + "/base_footprint")

    def test_2_tf_tree_per_rover(self):
        for name, (x, y) in ROVERS.items():
            t = self.tf.lookup_transform("map", name + "/left_camera_optical_frame", rospy.Time(0),
                                         rospy.Duration(30))
            # The camera is on the mast, within half a metre of the rover.
            self.assertLess(math.hypot(t.transform.translation.x - x, t.transform.translation.y - y), 0.5)

    def test_3_commands_go_to_one_rover(self):
        pub = rospy.Publisher("/gamma/cmd_vel", Twist, queue_size=10)
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0, timeout=30))
        t = Twist()
        t.linear.x = 0.3

        def gamma_moved():
            pub.publish(t)  # re-sent (the drive brakes when commands stop)
            g = self.truth["gamma"].pose.pose.position
            return math.hypot(g.x - 4.0, g.y + 4.0) > 0.1

        self.assertTrue(wait_for(gamma_moved, timeout=30), self.truth["gamma"].pose.pose.position)
        a = self.truth["alpha"].pose.pose.position
        self.assertAlmostEqual(a.x, -4.0, delta=1e-6)  # alpha did not


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "multi_rover_test", MultiRoverTest)
