#!/usr/bin/env python3
"""rostest: DriveDistance and TurnAngle hand their moves to the simulator's
locomotor controller through the executive's locomotor_command binding, and
end on its status (executive_tasks.test)."""
import math
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from sstar_msgs.msg import LocomotorCommand, LocomotorStatus, MissionStatus
from std_msgs.msg import String
from wait_util import wait_for


def yaw(q):
    return math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))


class ExecutiveTasksTest(unittest.TestCase):
    def test_distance_and_angle_tasks_run_on_the_robots_controller(self):
        rospy.init_node("executive_tasks_test")
        statuses, commands, odom, status = [], [], [], []
        rospy.Subscriber("/rover/locomotor/status", LocomotorStatus, status.append)
        rospy.Subscriber("/rover/mission_status", MissionStatus, statuses.append)
        rospy.Subscriber("/rover/locomotor/command", LocomotorCommand, commands.append)
        rospy.Subscriber("/rover/ground_truth", Odometry, odom.append)
        pub = rospy.Publisher("/rover/mission", String, queue_size=1, latch=True)
        # Commands flowing (the 10 Hz set-points) means their subscriber is
        # connected, so the test sees the tasks too.
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0 and odom and commands))
        start = odom[-1].pose.pose
        pub.publish(String("start drive distance (0.5); turn angle (90) end"))
        self.assertTrue(wait_for(lambda: any(s.state == MissionStatus.SUCCEEDED for s in statuses)),
                        [(s.state, s.message) for s in statuses])
        end = odom[-1].pose.pose
        # The controller's exact moves: half a metre ahead, then a quarter turn left.
        self.assertAlmostEqual(math.hypot(end.position.x - start.position.x, end.position.y - start.position.y),
                               0.5, delta=0.02)
        turned = math.remainder(yaw(end.orientation) - yaw(start.orientation), 2 * math.pi)
        self.assertAlmostEqual(turned, math.pi / 2, delta=0.03)
        modes = [c.mode for c in commands]
        self.assertIn(LocomotorCommand.MOVE_DISTANCE, modes)
        self.assertIn(LocomotorCommand.TURN_ANGLE, modes)
        tasks = [c for c in commands if c.mode in (LocomotorCommand.MOVE_DISTANCE, LocomotorCommand.TURN_ANGLE)]
        self.assertTrue(all(c.blocking for c in tasks))
        # While a task ran, no velocity set-point was sent (the task owns the
        # wheels): none after the task and stamped before the status saying it
        # is done. "After" is the order received: set-points and tasks share
        # one publisher, so the test gets them in the order sent; a set-point
        # sent just before a task can carry the task's stamp. The status is
        # the simulator's, stamped with its time; the executive may get it
        # before the /clock tick of the same step, so a set-point it sends
        # once it knows may be stamped a step or so earlier (0.05 s allowed).
        slack = rospy.Duration(0.05)
        for task in tasks:
            done = [st.header.stamp for st in status if st.command_id == task.id and
                    st.state == LocomotorStatus.SUCCEEDED]
            self.assertTrue(done, task)
            sent = next(i for i, c in enumerate(commands) if c is task)
            during = [c for c in commands[sent + 1:] if c.mode == LocomotorCommand.VELOCITY and
                      c.header.stamp < done[0] - slack]
            self.assertEqual(during, [], "set-points sent while task %d ran (stamped %.3f to %.3f s)" %
                             (task.id, task.header.stamp.to_sec(), done[0].to_sec()))
        # And the controller never refused one: a blocking task refuses set-points.
        self.assertEqual([(st.header.stamp.to_sec(), st.message) for st in status
                          if st.state == LocomotorStatus.REFUSED], [])

if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "executive_tasks", ExecutiveTasksTest)
