#!/usr/bin/env python3
"""rostest: with the mast's state bound from joint_states, a mission that
raises the mast and turns the camera completes, and the MastState mirror
shows the mast where it was sent (executive_joint_states.test)."""
import math
import unittest

import rospy
import rostest
from sensor_msgs.msg import JointState
from sstar_msgs.msg import MissionStatus, RepresentationState
from std_msgs.msg import String
from wait_util import wait_for


class ExecutiveJointStatesTest(unittest.TestCase):
    def test_the_mast_behaviours_end_on_joint_states(self):
        rospy.init_node("executive_joint_states_test")
        statuses, mast, joints = [], [], []
        rospy.Subscriber("/rover/mission_status", MissionStatus, statuses.append)
        rospy.Subscriber("/rover/representations/MastState", RepresentationState, mast.append)
        rospy.Subscriber("/rover/joint_states", JointState, joints.append)
        pub = rospy.Publisher("/rover/mission", String, queue_size=1, latch=True)
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0 and joints))
        pub.publish(String("start raise mast (); turn camera (30) end"))
        self.assertTrue(wait_for(lambda: any(s.state == MissionStatus.SUCCEEDED for s in statuses)),
                        [(s.state, s.message) for s in statuses])
        done = next(s for s in statuses if s.state == MissionStatus.SUCCEEDED)
        # The mirrors come on their own connection, at their own rate: wait
        # for one of a MastState written since the mission ended (joint_states
        # writes it at 50 Hz), not one from while the camera still turned.
        self.assertTrue(wait_for(lambda: mast and mast[-1].stamp >= done.header.stamp, timeout=30),
                        (done.header.stamp.to_sec(), mast[-1:]))
        self.assertEqual(mast[-1].writer, "executive")
        fields = {f.name: f.number for f in mast[-1].fields if f.name != "busy"}
        self.assertAlmostEqual(fields["height"], 0.35, delta=0.011)
        self.assertAlmostEqual(fields["yaw"], math.radians(30), delta=0.011)
        # The same as the simulator's joints say.
        last = joints[-1]
        self.assertAlmostEqual(last.position[last.name.index("mast_yaw_joint")], fields["yaw"], delta=0.011)


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "executive_joint_states", ExecutiveJointStatesTest)
