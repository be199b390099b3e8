#!/usr/bin/env python3
"""rostest: the two ensure clauses of thesis 5.5.5 (ensure_5_5_5_*.test), the
mission "scan for the red target, then approach it while tracking it" in
the crate field, where a crate stands on the way. Asserted from the trace,
the exceptions, the bumpers and the ground truth:

~scheme = behaviour, `ensure ( B_ MaintainSafeDistance(10.0) )`:
- the mission succeeds and the rover ends near the red target;
- MaintainSafeDistance runs for exactly as long as W1 (starts with, ends
  with);
- the rover got round the crate (it came within ~near metres of it) without
  touching anything: no bumper press, so Collide never ran, while W1 ran.

~scheme = predicate, `ensure ( MIN_PROXIMITY>=10.0 )`:
- the mission succeeds (an exception does not end it, 5.2.3);
- the rover came closer than 10 cm (a bumper press on the crate) and W1
  recorded predicate-failed exceptions for it, each while W1 ran, each
  with the MIN_PROXIMITY value that failed (below 0.1 m), each with the
  rover at the crate (ground truth, within ~at_obstacle metres of it).
"""
import math
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from sstar_msgs.msg import (BehaviourStatus, BumperState, ExceptionRecord, MissionStatus,
                            TraceEvent)
from std_msgs.msg import String
from wait_util import mission_end, wait_for


class EnsureTest(unittest.TestCase):
    def test_the_ensure_clause(self):
        rospy.init_node("ensure_test")
        scheme = rospy.get_param("~scheme")
        target = rospy.get_param("~target")    # [x, y], world frame
        obstacle = rospy.get_param("~obstacle")  # [x, y], world frame
        reach = rospy.get_param("~reach", 1.6)
        near = rospy.get_param("~near", 1.0)
        at_obstacle = rospy.get_param("~at_obstacle", 0.9)
        trace, statuses, exceptions, truth, presses = [], [], [], [], []
        pressed = [False]

        def on_bumpers(m):
            if m.any and not pressed[0]:
                presses.append(m.header.stamp.to_sec())
            pressed[0] = m.any

        subs = [rospy.Subscriber("/rover/trace", TraceEvent, trace.append, queue_size=1000),
                rospy.Subscriber("/rover/mission_status", MissionStatus, statuses.append),
                rospy.Subscriber("/rover/exceptions", ExceptionRecord, exceptions.append,
                                 queue_size=1000)]
        rospy.Subscriber("/rover/bumpers", BumperState, on_bumpers, queue_size=100)
        rospy.Subscriber("/rover/ground_truth", Odometry,
                         lambda m: truth.append((m.header.stamp.to_sec(), m.pose.pose.position.x,
                                                 m.pose.pose.position.y)), queue_size=100)
        pub = rospy.Publisher("/rover/mission", String, queue_size=1, latch=True)
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0 and truth and
                                 all(s.get_num_connections() > 0 for s in subs)))
        with open(rospy.get_param("~mission_file")) as f:
            pub.publish(String(f.read()))
        final = mission_end(statuses, timeout=rospy.get_param("~timeout", 300.0), trace=trace,
                            exceptions=exceptions)
        self.assertIsNotNone(final, "the mission did not end")
        self.assertEqual(final.state, MissionStatus.SUCCEEDED, (final.state, final.diagnostics))

        def changes(instance, to_state):
            return [e.stamp.to_sec() for e in trace if e.instance == instance and
                    e.to_state == to_state and e.from_state != to_state]

        w_start = changes("W1", BehaviourStatus.RUNNING)
        w_end = changes("W1", BehaviourStatus.SUCCEEDED)
        self.assertEqual((len(w_start), len(w_end)), (1, 1), "W1 ran once")
        w_start, w_end = w_start[0], w_end[0]
        during = [(t, x, y) for t, x, y in truth if w_start <= t <= w_end]
        self.assertGreater(len(during), 10)
        # It got there: the rover at the end is near the red target.
        _, x, y = during[-1]
        self.assertLess(math.hypot(target[0] - x, target[1] - y), reach, (x, y))
        closest = min(math.hypot(obstacle[0] - x, obstacle[1] - y) for _, x, y in during)
        presses_during = [p for p in presses if w_start <= p <= w_end]
        collide_runs = [t for t in changes("executive/Collide", BehaviourStatus.RUNNING)
                        if w_start <= t <= w_end]

        if scheme == "behaviour":
            msd_start = changes("W1/MaintainSafeDistance", BehaviourStatus.RUNNING)
            msd_end = changes("W1/MaintainSafeDistance", BehaviourStatus.SUCCEEDED)
            self.assertEqual((len(msd_start), len(msd_end)), (1, 1))
            self.assertAlmostEqual(msd_start[0], w_start, delta=0.05)
            self.assertAlmostEqual(msd_end[0], w_end, delta=0.05)
            self.assertLess(closest, near, "the rover never came near the crate")
            if presses_during:
                p = presses_during[0]
                at = min(truth, key=lambda s: abs(s[0] - p))
                self.fail("a bumper was pressed at %.2f s, the rover at (%.2f, %.2f); W1 ran from "
                          "%.2f to %.2f s" % (p, at[1], at[2], w_start, w_end))
            self.assertEqual(collide_runs, [])
            self.assertEqual([(e.kind, e.source, e.what) for e in exceptions
                              if e.kind != ExceptionRecord.RUNTIME_ERROR], [])
        else:
            self.assertGreater(len(presses_during), 0, "the rover never touched the crate")
            failed = [e for e in exceptions if e.kind == ExceptionRecord.PREDICATE_FAILED]
            self.assertGreater(len(failed), 0, "no predicate-failed exception")
            for e in failed:
                self.assertEqual((e.source, e.what), ("W1", "MIN_PROXIMITY >= 10.0"))
                self.assertTrue(w_start <= e.stamp.to_sec() <= w_end, e.stamp.to_sec())
                values = {v.name: v.number for v in e.values}
                self.assertIn("MIN_PROXIMITY", values, e.values)
                self.assertLess(values["MIN_PROXIMITY"], 0.1, e.values)
            # Each came with the rover at the crate (ground truth): a sonar
            # hears it closer than 10 cm when the rover's origin is within
            # 0.63 m of the crate's centre (sonars up to 0.25 m from the
            # origin, the crate's corners 0.28 m from its centre), plus
            # what the rover drives while a reading ages (~at_obstacle in
            # all; runs here measured up to 0.62 m). Not "within a second
            # of a press": after a press Collide backs off and turns and
            # GoTo heads back in, so a crate 5 cm away may be heard seconds
            # from any press.
            for e in failed:
                t = e.stamp.to_sec()
                at = min(truth, key=lambda s: abs(s[0] - t))
                gap = math.hypot(obstacle[0] - at[1], obstacle[1] - at[2])
                self.assertLess(gap, at_obstacle,
                                "a predicate-failed exception at %.2f s with the rover at (%.2f, "
                                "%.2f), %.2f m from the crate; presses %s" %
                                (t, at[1], at[2], gap, presses))


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "ensure", EnsureTest)
