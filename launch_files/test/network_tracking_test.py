#!/usr/bin/env python3
"""rostest: thesis figures 10 and 11, behaviour-based target tracking from a
network file (networks/target_tracking_fig1{0,1}.network.yaml, published on
/rover/network: no mission, no compiler) in the simulator, with the
executive's vision (network_tracking_fig10.test, network_tracking_fig11.test).
Asserted from the trace, the mirrors and the rover's ground truth:

- the network succeeds (its `until`: every target analysed), and the
  TargetList mirror says so;
- for each target, in the list's order, the behaviours start in the
  figure's chain: SelectCurrentTarget, ScanForTarget, then TrackTarget and
  GoToTarget (in either order, within a second), then UpdateTargetList once
  GoToTarget has ended; the next SelectCurrentTarget starts after that;
- each GoToTarget ends with the rover near its target, and TrackTarget ends
  with it;
- with ~collisions (figure 11): the executive's Collide is the figure's (a
  warning says so), the rover bumped into something, GoToTarget was
  inhibited meanwhile while TrackTarget kept running, and it resumed.
"""
import math
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from sstar_msgs.msg import BehaviourStatus, Diagnostic, MissionStatus, RepresentationState, TraceEvent
from std_msgs.msg import String
from wait_util import mission_end, wait_for

CHAIN = ("SelectCurrentTarget", "ScanForTarget", "TrackTarget", "GoToTarget", "UpdateTargetList")


def fields(rep):
    return {f.name: {0: f.boolean, 1: f.integer, 2: f.number, 3: f.text}.get(f.kind, f.text)
            for f in rep.fields}


class NetworkTrackingTest(unittest.TestCase):
    def test_the_network_analyses_every_target_in_turn(self):
        rospy.init_node("network_tracking_test")
        expected = rospy.get_param("~expected")
        positions = rospy.get_param("~positions")  # name -> [x, y], world frame
        reach = rospy.get_param("~reach", 1.6)
        collisions = rospy.get_param("~collisions", False)
        trace, statuses, truth, reps = [], [], [None], {}
        ends = []  # (instance, stamp, pose) at each GoToTarget end

        def on_trace(e):
            trace.append(e)
            if (e.instance == "GoToTarget" and e.to_state == BehaviourStatus.SUCCEEDED and
                    e.from_state in (BehaviourStatus.RUNNING, BehaviourStatus.INHIBITED) and truth[0]):
                ends.append((e.stamp.to_sec(), truth[0].pose.pose.position))

        subs = [rospy.Subscriber("/rover/trace", TraceEvent, on_trace, queue_size=1000),
                rospy.Subscriber("/rover/mission_status", MissionStatus, statuses.append)]
        rospy.Subscriber("/rover/ground_truth", Odometry, lambda m: truth.__setitem__(0, m))
        rospy.Subscriber("/rover/representations/TargetList", RepresentationState,
                         lambda m: reps.__setitem__("TargetList", fields(m)))
        pub = rospy.Publisher("/rover/network", String, queue_size=1, latch=True)
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0 and truth[0] is not None and
                                 all(s.get_num_connections() > 0 for s in subs)))
        with open(rospy.get_param("~network_file")) as f:
            pub.publish(String(f.read()))
        final = mission_end(statuses, timeout=rospy.get_param("~timeout", 400.0), trace=trace)
        self.assertIsNotNone(final, "the network did not end")
        self.assertEqual(final.state, MissionStatus.SUCCEEDED, (final.state, final.diagnostics))
        self.assertEqual(final.message, "until TargetList.analysed == TargetList.count")
        self.assertTrue(wait_for(lambda: reps.get("TargetList", {}).get("analysed") == len(expected),
                                 timeout=10), reps)
        self.assertEqual(reps["TargetList"]["count"], len(expected))

        def changes(instance, to_state):
            # Starts (from armed: not resumes after an inhibition) and ends
            # of a run (not an armed instance stopped as the network goes,
            # nor the lines an ended one gets when its counter changes).
            if to_state == BehaviourStatus.RUNNING:
                was = (BehaviourStatus.ACTIVE,)
            else:
                was = (BehaviourStatus.RUNNING, BehaviourStatus.INHIBITED)
            return [e.stamp.to_sec() for e in trace if e.instance == instance and
                    e.to_state == to_state and e.from_state in was]

        starts = {b: changes(b, BehaviourStatus.RUNNING) for b in CHAIN}
        for b in CHAIN:
            self.assertEqual(len(starts[b]), len(expected), (b, starts[b]))
        go_end = changes("GoToTarget", BehaviourStatus.SUCCEEDED)
        track_end = changes("TrackTarget", BehaviourStatus.SUCCEEDED)
        self.assertEqual(len(go_end), len(expected), go_end)
        self.assertEqual(len(track_end), len(expected), track_end)
        for k in range(len(expected)):
            select, scan, track, go, update = (starts[b][k] for b in CHAIN)
            self.assertLessEqual(select, scan, k)
            self.assertLessEqual(scan, min(track, go), k)
            self.assertLess(abs(track - go), 1.0, (k, track, go))
            self.assertLessEqual(go_end[k], update, k)
            self.assertGreaterEqual(track_end[k], go_end[k] - 1e-6, k)
            self.assertLess(track_end[k], go_end[k] + 1.0, k)
            if k + 1 < len(expected):
                self.assertLessEqual(update, starts["SelectCurrentTarget"][k + 1], k)

        # Each target reached, in the list's order.
        self.assertEqual(len(ends), len(expected), ends)
        for (stamp, p), name in zip(ends, expected):
            nearest = min(positions, key=lambda n: math.hypot(positions[n][0] - p.x, positions[n][1] - p.y))
            self.assertEqual(nearest, name, (stamp, p.x, p.y))
            self.assertLess(math.hypot(positions[name][0] - p.x, positions[name][1] - p.y), reach,
                            (name, p.x, p.y))

        if collisions:
            warned = [d.message for d in final.diagnostics if d.severity == Diagnostic.WARNING]
            self.assertTrue(any("executive/Collide" in w for w in warned), final.diagnostics)
            collide = changes("executive/Collide", BehaviourStatus.RUNNING)
            self.assertTrue(collide, "the rover never bumped into anything")
            inhibited = [e for e in trace if e.instance == "GoToTarget" and
                         e.from_state == BehaviourStatus.RUNNING and e.to_state == BehaviourStatus.INHIBITED]
            self.assertTrue(inhibited, "GoToTarget was never inhibited")
            for e in inhibited:
                self.assertTrue(any(abs(e.stamp.to_sec() - t) < 0.05 for t in collide), e.stamp.to_sec())
                before = [t for t in trace if t.instance == "TrackTarget" and t.stamp <= e.stamp]
                self.assertTrue(before and before[-1].to_state == BehaviourStatus.RUNNING, before[-1:])
                resumed = [t for t in trace if t.instance == "GoToTarget" and t.stamp >= e.stamp and
                           t.from_state == BehaviourStatus.INHIBITED and t.to_state == BehaviourStatus.RUNNING]
                self.assertTrue(resumed, "GoToTarget did not resume after %.2f" % e.stamp.to_sec())


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "network_tracking", NetworkTrackingTest)
