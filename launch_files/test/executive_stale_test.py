#!/usr/bin/env python3
"""rostest: the simulator stops mid-mission; the executive raises a
stale-sensor exception and commands the rover to stop (executive_stale.test)."""
import time
import unittest

import rosnode
import rospy
import rostest
from geometry_msgs.msg import Twist
from sstar_msgs.msg import ExceptionRecord, MissionStatus
from std_msgs.msg import String
from wait_util import wait_for


class ExecutiveStaleTest(unittest.TestCase):
    def test_stopping_the_simulator_raises_a_stale_sensor_exception_and_a_stop(self):
        rospy.init_node("executive_stale_test")
        statuses, exceptions, commands = [], [], []
        rospy.Subscriber("/rover/mission_status", MissionStatus, statuses.append)
        rospy.Subscriber("/rover/exceptions", ExceptionRecord, exceptions.append)
        rospy.Subscriber("/rover/cmd_vel", Twist, lambda m: commands.append((time.time(), m)))
        pub = rospy.Publisher("/rover/mission", String, queue_size=1, latch=True)
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0))
        pub.publish(String("start move forward (50) end"))
        self.assertTrue(wait_for(lambda: any(s.state == MissionStatus.RUNNING for s in statuses)))
        self.assertTrue(wait_for(lambda: any(m.linear.x > 0.05 for _, m in commands)),
                        "the mission drives the rover")
        self.assertEqual([e for e in exceptions if "stale" in e.what], [])

        rosnode.kill_nodes(["/sim"])
        killed = time.time()
        self.assertTrue(wait_for(lambda: any("stale" in e.what for e in exceptions), 30),
                        [e.what for e in exceptions])
        stale = [e for e in exceptions if "stale" in e.what][0]
        self.assertEqual(stale.kind, ExceptionRecord.RUNTIME_ERROR)
        self.assertTrue(stale.source.startswith("executive/"), stale.source)
        # Commanded to stop after the sensors went quiet.
        self.assertTrue(wait_for(lambda: any(t > killed and m.linear.x == 0.0 and m.angular.z == 0.0
                                             for t, m in commands), 10))
        # And held: no drive command after the stop.
        time.sleep(0.5)
        last = [m for t, m in commands if t > killed][-1]
        self.assertEqual((last.linear.x, last.angular.z), (0.0, 0.0))


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "executive_stale", ExecutiveStaleTest)
