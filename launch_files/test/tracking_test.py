#!/usr/bin/env python3
"""rostest: a target-tracking mission of thesis 5.5.3 (or 5.5.4) in the
simulator, with the executive's vision (tracking_*.test). Asserted from the
trace and the rover's ground truth, not just that the mission ran:

- the mission succeeds;
- each GoToTarget ends with the rover near a target, the targets in the
  order ~expected names, each within ~reach metres of where the world puts
  it (the stop distance is measured from the mast camera by stereo);
- TrackTarget runs alongside every GoToTarget ([GoTo, Track) list: they
  start together, Track ends once the target is analysed, not before GoTo);
- with ~collisions, the rover bumped into something on the way, GoToTarget
  was inhibited meanwhile while TrackTarget kept running, and the mission
  still completed (5.5.4).
"""
import math
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from sstar_msgs.msg import BehaviourStatus, MissionStatus, TraceEvent
from std_msgs.msg import String
from wait_util import mission_end, wait_for


class TrackingTest(unittest.TestCase):
    def test_the_mission_visits_its_targets_in_order(self):
        rospy.init_node("tracking_test")
        expected = rospy.get_param("~expected")
        positions = rospy.get_param("~positions")  # name -> [x, y], world frame
        reach = rospy.get_param("~reach", 1.6)
        collisions = rospy.get_param("~collisions", False)
        timeout = rospy.get_param("~timeout", 400.0)
        trace, statuses, truth = [], [], [None]
        visits = []  # (instance, pose) at each GoToTarget success

        def on_trace(e):
            trace.append(e)
            # Its end (not the later lines an ended instance gets when
            # Collide's inhibitions change its counter).
            if ("GoToTarget" in e.instance and e.to_state == BehaviourStatus.SUCCEEDED and
                    e.from_state != BehaviourStatus.SUCCEEDED and truth[0]):
                visits.append((e.instance, truth[0].pose.pose.position))

        trace_sub = rospy.Subscriber("/rover/trace", TraceEvent, on_trace, queue_size=1000)
        status_sub = rospy.Subscriber("/rover/mission_status", MissionStatus, statuses.append)
        rospy.Subscriber("/rover/ground_truth", Odometry, lambda m: truth.__setitem__(0, m))
        # The mission is sent once everything is listening (the trace is not
        # latched: its first events must not be missed).
        pub = rospy.Publisher("/rover/mission", String, queue_size=1, latch=True)
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0 and truth[0] is not None and
                                 trace_sub.get_num_connections() > 0 and
                                 status_sub.get_num_connections() > 0))
        with open(rospy.get_param("~mission_file")) as f:
            pub.publish(String(f.read()))
        final = mission_end(statuses, timeout=timeout, trace=trace)
        self.assertIsNotNone(final, "the mission did not end")
        self.assertEqual(final.state, MissionStatus.SUCCEEDED, (final.state, final.diagnostics))

        # The targets, in order, each reached.
        self.assertEqual(len(visits), len(expected), visits)
        for (instance, p), name in zip(visits, expected):
            nearest = min(positions, key=lambda n: math.hypot(positions[n][0] - p.x, positions[n][1] - p.y))
            self.assertEqual(nearest, name, (instance, p.x, p.y))
            self.assertLess(math.hypot(positions[name][0] - p.x, positions[name][1] - p.y), reach,
                            (instance, name, p.x, p.y))

        # [GoTo, Track): started together, Track ended when (not before) GoTo did.
        def when(instance, state):
            return [e.stamp.to_sec() for e in trace if e.instance == instance and e.to_state == state]
        for instance, _ in visits:
            track = instance.replace("GoToTarget", "TrackTarget")
            go_start = when(instance, BehaviourStatus.RUNNING)
            track_start = when(track, BehaviourStatus.RUNNING)
            self.assertTrue(go_start and track_start, (instance, track))
            self.assertAlmostEqual(go_start[0], track_start[0], delta=0.05)
            go_end, track_end = when(instance, BehaviourStatus.SUCCEEDED), when(track, BehaviourStatus.SUCCEEDED)
            self.assertTrue(go_end and track_end, (instance, track))
            self.assertGreaterEqual(track_end[0], go_end[0] - 1e-6)

        if collisions:
            # Collide ran; while it did, the GoToTarget then going was
            # inhibited and its TrackTarget was not.
            collide = [e for e in trace if e.instance == "executive/Collide" and e.to_state == BehaviourStatus.RUNNING]
            self.assertTrue(collide, "the rover never bumped into anything")
            inhibited = [e for e in trace if "GoToTarget" in e.instance and
                         e.from_state == BehaviourStatus.RUNNING and e.to_state == BehaviourStatus.INHIBITED]
            self.assertTrue(inhibited, "GoToTarget was never inhibited")
            for e in inhibited:
                track = e.instance.replace("GoToTarget", "TrackTarget")
                before = [t for t in trace if t.instance == track and t.stamp <= e.stamp]
                self.assertTrue(before and before[-1].to_state == BehaviourStatus.RUNNING, (e.instance, before[-1:]))
                resumed = [t for t in trace if t.instance == e.instance and t.stamp >= e.stamp and
                           t.from_state == BehaviourStatus.INHIBITED]
                self.assertTrue(resumed, "GoToTarget did not resume after " + e.instance)


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "tracking", TrackingTest)
