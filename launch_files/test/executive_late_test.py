#!/usr/bin/env python3
"""rostest: the executive starts after the simulator's clock has run for
seconds; no sensor is stale for the time before its subscriptions connected,
and a mission runs (executive_late.test)."""
import time
import unittest

import rospy
import rostest
from sstar_msgs.msg import ExceptionRecord, MissionStatus
from std_msgs.msg import String
from wait_util import mission_end, wait_for


class ExecutiveLateTest(unittest.TestCase):
    def test_a_late_executive_calls_no_sensor_stale(self):
        rospy.init_node("executive_late_test")
        statuses, exceptions = [], []
        rospy.Subscriber("/rover/mission_status", MissionStatus, statuses.append)
        rospy.Subscriber("/rover/exceptions", ExceptionRecord, exceptions.append)
        pub = rospy.Publisher("/rover/mission", String, queue_size=1, latch=True)
        self.assertTrue(wait_for(lambda: statuses and pub.get_num_connections() > 0))
        # The executive is up (its status is latched), and the sim's clock
        # had run for a while before it: the case this test is about.
        self.assertGreater(rospy.Time.now().to_sec(), 4.0)
        # Its watchdog checks every 50 ms of wall time; the sensors' limits
        # are 1-2 s of sim time (0.5-1 s of wall time here).
        time.sleep(2.0)
        self.assertEqual([(e.source, e.what) for e in exceptions], [])
        pub.publish(String("start move forward (0.3) end"))
        final = mission_end(statuses, timeout=60, exceptions=exceptions)
        self.assertIsNotNone(final, "the mission did not end")
        self.assertEqual(final.state, MissionStatus.SUCCEEDED, (final.state, final.message))
        self.assertEqual([(e.source, e.what) for e in exceptions], [])


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "executive_late", ExecutiveLateTest)
