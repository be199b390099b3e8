#!/usr/bin/env python3
"""rostest: the executive, asked to shut down mid-mission (as roslaunch and
rosnode kill do), aborts the mission and commands a stop before it exits
(executive_shutdown.test)."""
import time
import unittest

import rosnode
import rospy
import rostest
from geometry_msgs.msg import Twist
from sstar_msgs.msg import MissionStatus
from std_msgs.msg import String
from wait_util import wait_for


class ExecutiveShutdownTest(unittest.TestCase):
    def test_shutting_down_aborts_the_mission_and_commands_a_stop(self):
        rospy.init_node("executive_shutdown_test")
        statuses, commands = [], []
        rospy.Subscriber("/rover/mission_status", MissionStatus, statuses.append)
        rospy.Subscriber("/rover/cmd_vel", Twist, lambda m: commands.append((time.time(), m)))
        pub = rospy.Publisher("/rover/mission", String, queue_size=1, latch=True)
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0))
        pub.publish(String("start move forward (50) end"))
        self.assertTrue(wait_for(lambda: any(m.linear.x > 0.05 for _, m in commands)))

        asked = time.time()
        rosnode.kill_nodes(["/rover/executive"])
        self.assertTrue(wait_for(lambda: any(s.state == MissionStatus.ABORTED for s in statuses), 30),
                        [(s.state, s.message) for s in statuses])
        aborted = [s for s in statuses if s.state == MissionStatus.ABORTED][0]
        self.assertEqual(aborted.message, "the executive shut down")
        self.assertTrue(wait_for(lambda: any(t > asked and m.linear.x == 0 and m.angular.z == 0
                                             for t, m in commands), 10))
        # And it is gone.
        self.assertTrue(wait_for(lambda: "/rover/executive" not in rosnode.get_node_names(), 30))


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "executive_shutdown", ExecutiveShutdownTest)
