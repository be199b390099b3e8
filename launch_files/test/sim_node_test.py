#!/usr/bin/env python3
"""rostest of the sim node: commands move the rover, refusals are reported,
the estimate services answer, and the topics carry what docs/simulator.md
says. Run by sim_node.test (simulated time)."""
import math
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import CameraInfo, JointState, Range
from sstar_msgs.msg import BumperState, LocomotorCommand, LocomotorStatus, MastCommand, MastStatus
from sstar_msgs.srv import EstimateLocomotorCommand, EstimateMastCommand
from visualization_msgs.msg import Marker, MarkerArray

NS = "/rover/"


class Latest:
    """The latest message of a topic."""

    def __init__(self, topic, kind):
        self.msg = None
        self.count = 0
        self.sub = rospy.Subscriber(topic, kind, self._cb, queue_size=10)

    def _cb(self, msg):
        self.msg = msg
        self.count += 1

    def wait(self, predicate=lambda m: True, timeout=30.0):
        """Waits up to `timeout` wall seconds for a message satisfying
        predicate (wall time: simulated time may run at any rate)."""
        end = time.monotonic() + timeout
        while not rospy.is_shutdown() and time.monotonic() < end:
            if self.msg is not None and predicate(self.msg):
                return self.msg
            time.sleep(0.02)
        return None


def yaw_of(q):
    return 2 * math.atan2(q.z, q.w)


class SimNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("sim_node_test")
        cls.truth = Latest(NS + "ground_truth", Odometry)
        cls.odom = Latest(NS + "odom", Odometry)
        cls.status = Latest(NS + "locomotor/status", LocomotorStatus)
        cls.mast = Latest(NS + "mast/status", MastStatus)
        cls.joints = Latest(NS + "joint_states", JointState)
        cls.bumpers = Latest(NS + "bumpers", BumperState)
        cls.sonar = Latest(NS + "sonar/sonar_0", Range)
        cls.left_info = Latest(NS + "stereo/left/camera_info", CameraInfo)
        cls.right_info = Latest(NS + "stereo/right/camera_info", CameraInfo)
        cls.cmd = rospy.Publisher(NS + "locomotor/command", LocomotorCommand, queue_size=10, latch=True)
        cls.mast_cmd = rospy.Publisher(NS + "mast/command", MastCommand, queue_size=10, latch=True)
        cls.cmd_vel = rospy.Publisher(NS + "cmd_vel", Twist, queue_size=10)
        assert cls.truth.wait(timeout=60), "no ground truth from the sim node"

    def test_1_move_distance_blocking(self):
        start = self.truth.wait().pose.pose.position.x
        c = LocomotorCommand(mode=LocomotorCommand.MOVE_DISTANCE, distance=1.0, blocking=True, id=11)
        self.cmd.publish(c)
        done = self.status.wait(lambda m: m.command_id == 11 and m.state == LocomotorStatus.SUCCEEDED, 60)
        self.assertIsNotNone(done, "MOVE_DISTANCE did not succeed")
        rospy.sleep(0.2)
        x = self.truth.msg.pose.pose.position.x
        self.assertAlmostEqual(x - start, 1.0, delta=0.02)
        # The odometry saw about the same (it drifts with seeded noise).
        self.assertAlmostEqual(self.odom.msg.pose.pose.position.x, x - start, delta=0.1)

    def test_2_blocking_refuses_then_stop(self):
        self.cmd.publish(LocomotorCommand(mode=LocomotorCommand.TURN_ANGLE, angle=math.pi, blocking=True, id=21))
        self.assertIsNotNone(self.status.wait(lambda m: m.command_id == 21 and m.busy, 30))
        self.cmd.publish(LocomotorCommand(mode=LocomotorCommand.MOVE_DISTANCE, distance=1.0, id=22))
        refused = self.status.wait(lambda m: m.state == LocomotorStatus.REFUSED, 30)
        self.assertIsNotNone(refused, "a command during a blocking one was not refused")
        self.assertIn("blocking", refused.message)
        self.cmd.publish(LocomotorCommand(mode=LocomotorCommand.STOP, id=23))
        self.assertIsNotNone(self.status.wait(lambda m: m.command_id == 23 and m.state != LocomotorStatus.REFUSED, 30))

    def test_3_cmd_vel_turns_and_nan_is_refused(self):
        yaw0 = yaw_of(self.truth.wait().pose.pose.orientation)
        t = Twist()
        t.angular.z = 0.5
        for _ in range(20):
            self.cmd_vel.publish(t)
            rospy.sleep(0.05)
        rospy.sleep(0.5)
        yaw1 = yaw_of(self.truth.msg.pose.pose.orientation)
        self.assertGreater(abs(math.atan2(math.sin(yaw1 - yaw0), math.cos(yaw1 - yaw0))), 0.1)
        bad = Twist()
        bad.linear.x = float("nan")
        self.cmd_vel.publish(bad)
        refused = self.status.wait(lambda m: m.state == LocomotorStatus.REFUSED, 30)
        self.assertIsNotNone(refused, "NaN cmd_vel was not refused")
        # And the rover brakes when cmd_vel stops (0.5 s timeout).
        rospy.sleep(1.5)
        self.assertAlmostEqual(self.truth.msg.twist.twist.angular.z, 0.0, delta=1e-6)

    def test_4_mast(self):
        c = MastCommand(mode=MastCommand.ABSOLUTE, joints=MastCommand.HEIGHT | MastCommand.YAW, height=0.2,
                        yaw=0.5, id=31)
        self.mast_cmd.publish(c)
        done = self.mast.wait(lambda m: m.command_id == 31 and not m.busy and m.state == MastStatus.SUCCEEDED, 60)
        self.assertIsNotNone(done, "the mast command did not complete")
        self.assertAlmostEqual(done.height, 0.2, delta=1e-3)
        js = self.joints.wait(lambda m: "mast_lift_joint" in m.name)
        self.assertAlmostEqual(js.position[js.name.index("mast_lift_joint")], 0.2, delta=1e-3)
        self.assertAlmostEqual(js.position[js.name.index("mast_yaw_joint")], 0.5, delta=1e-3)

    def test_5_estimates(self):
        rospy.wait_for_service(NS + "locomotor/estimate", 30)
        est = rospy.ServiceProxy(NS + "locomotor/estimate", EstimateLocomotorCommand)
        r = est(LocomotorCommand(mode=LocomotorCommand.MOVE_DISTANCE, distance=2.0))
        self.assertTrue(r.accepted)
        self.assertGreater(r.estimate, 2.0 / 0.5)  # the rover's top speed is 0.5 m/s
        self.assertLess(r.estimate, 10.0)
        r = est(LocomotorCommand(mode=LocomotorCommand.MOVE_DISTANCE, distance=float("inf")))
        self.assertFalse(r.accepted)
        mest = rospy.ServiceProxy(NS + "mast/estimate", EstimateMastCommand)
        r = mest(MastCommand(mode=MastCommand.RELATIVE, joints=MastCommand.YAW, yaw=1.0))
        self.assertTrue(r.accepted)
        self.assertGreater(r.estimate, 1.0)  # yaw speed limit 1 rad/s

    def test_6_sensor_messages(self):
        s = self.sonar.wait()
        self.assertEqual(s.header.frame_id, "rover/sonar_0")
        self.assertEqual(s.radiation_type, Range.ULTRASOUND)
        self.assertAlmostEqual(s.max_range, 4.0, places=5)
        b = self.bumpers.wait()
        self.assertEqual(sorted(b.name), ["bumper_front", "bumper_left", "bumper_rear", "bumper_right"])
        left, right = self.left_info.wait(), self.right_info.wait()
        self.assertEqual((left.width, left.height), (640, 480))
        self.assertEqual(left.P[3], 0.0)
        self.assertAlmostEqual(right.P[3], -left.P[0] * 0.12, places=6)
        self.assertEqual(left.K, right.K)
        o = self.odom.wait()
        self.assertEqual((o.header.frame_id, o.child_frame_id), ("rover/odom", "rover/base_footprint"))

    def test_7_world_markers_are_latched(self):
        # A late subscriber gets the world: the empty field has only its
        # ground (after the DELETEALL that clears an earlier world).
        markers = Latest("/world_markers", MarkerArray).wait(timeout=30)
        self.assertIsNotNone(markers)
        self.assertEqual(markers.markers[0].action, Marker.DELETEALL)
        ground = [m for m in markers.markers if m.ns == "ground"]
        self.assertEqual(len(ground), 1)
        self.assertEqual((ground[0].scale.x, ground[0].scale.y), (40.0, 40.0))
        self.assertEqual(ground[0].header.frame_id, "map")


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "sim_node_test", SimNodeTest)
