#!/usr/bin/env python3
"""rostest: thesis figure 8, bump-and-turn, in the kerbs world
(bump_and_turn.test: kerbs and flat stones the sonar misses, the first across
the start). The mission runs Wander for ~duration seconds of
simulated time beside the executive's supporting Collide. Asserted from the
trace, the bumpers and the rover's ground truth:

- the mission succeeds, after ~duration seconds of simulated time;
- the rover bumped into something at least ~min_bumps times, and each time
  Collide took over: it started with a bumper pressed (on the press, or on
  another bumper pressed while one still was), Wander was inhibited while
  it ran and resumed when it ended;
- the rover kept moving: in every ~window seconds (windows 5 s apart) it
  drove at least ~min_path metres, it got more than 2 m from where it
  started, and it stayed in the arena.
"""
import math
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from sstar_msgs.msg import BehaviourStatus, BumperState, MissionStatus, TraceEvent
from std_msgs.msg import String
from wait_util import mission_end, wait_for


class BumpAndTurnTest(unittest.TestCase):
    def test_wander_and_collide_keep_the_rover_moving(self):
        rospy.init_node("bump_and_turn_test")
        ns = rospy.get_param("~rover", "rover")
        duration = rospy.get_param("~duration", 180.0)
        min_bumps = rospy.get_param("~min_bumps", 1)
        window = rospy.get_param("~window", 30.0)
        min_path = rospy.get_param("~min_path", 1.5)
        trace, statuses, truth, presses = [], [], [], []
        bumpers = []  # (stamp, pressed names) at each change

        def on_bumpers(m):
            now = [n for n, p in zip(m.name, m.pressed) if p]
            if not bumpers or bumpers[-1][1] != now:
                if now and (not bumpers or not bumpers[-1][1]):
                    presses.append(m.header.stamp.to_sec())
                bumpers.append((m.header.stamp.to_sec(), now))

        trace_sub = rospy.Subscriber("/%s/trace" % ns, TraceEvent, trace.append, queue_size=1000)
        status_sub = rospy.Subscriber("/%s/mission_status" % ns, MissionStatus, statuses.append)
        rospy.Subscriber("/%s/bumpers" % ns, BumperState, on_bumpers, queue_size=100)
        rospy.Subscriber("/%s/ground_truth" % ns, Odometry,
                         lambda m: truth.append((m.header.stamp.to_sec(), m.pose.pose.position.x,
                                                 m.pose.pose.position.y)), queue_size=100)
        pub = rospy.Publisher("/%s/mission" % ns, String, queue_size=1, latch=True)
        # The bumpers heard too before the mission goes: in the kerbs world the
        # first press comes three seconds in.
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0 and truth and bumpers and
                                 trace_sub.get_num_connections() > 0 and
                                 status_sub.get_num_connections() > 0))
        with open(rospy.get_param("~mission_file")) as f:
            pub.publish(String(f.read()))
        final = mission_end(statuses, timeout=duration + 120, trace=trace)
        self.assertIsNotNone(final, "the mission did not end")
        self.assertEqual(final.state, MissionStatus.SUCCEEDED, (final.state, final.diagnostics))

        def changes(instance, to_state):
            # Real changes only (an ended instance gets more lines when its
            # inhibition counter changes).
            return [e.stamp.to_sec() for e in trace if e.instance == instance and
                    e.to_state == to_state and e.from_state != to_state]

        wander_start = changes("Wander", BehaviourStatus.RUNNING)
        wander_end = changes("Wander", BehaviourStatus.SUCCEEDED)
        if not (wander_start and wander_end):
            # Say what happened instead: Wander's every trace line, gaps in
            # the trace, Collide's runs and the bumpers.
            seqs = [e.seq for e in trace]
            gaps = [(a, b) for a, b in zip(seqs, seqs[1:]) if b != a + 1]
            self.fail("Wander did not run and end: Wander %s; trace %d events, seq %s..%s, "
                      "gaps %s; Collide %s; bumpers %s" % (
                          [(round(e.stamp.to_sec(), 2), e.from_state, e.to_state, e.inhibitions,
                            e.note) for e in trace if e.instance == "Wander"],
                          len(trace), seqs[:1], seqs[-1:], gaps[:10],
                          [(round(e.stamp.to_sec(), 2), e.from_state, e.to_state) for e in trace
                           if e.instance == "executive/Collide"][:20],
                          bumpers[:10]))
        self.assertAlmostEqual(wander_end[0] - wander_start[0], duration, delta=1.0)

        # Each Collide run: after a press, with Wander inhibited meanwhile.
        collide_start = changes("executive/Collide", BehaviourStatus.RUNNING)
        collide_end = changes("executive/Collide", BehaviourStatus.SUCCEEDED)
        runs = [(s, min([e for e in collide_end if e >= s], default=None)) for s in collide_start]
        runs = [(s, e) for s, e in runs if wander_start[0] <= s < wander_end[0]]
        self.assertGreaterEqual(len(runs), min_bumps, (presses, collide_start))
        inhibited = changes("Wander", BehaviourStatus.INHIBITED)
        resumed = [t for t in wander_start[1:]]
        def pressed_at(t):
            # Collide starts on a bumper change with something pressed: a
            # press, or another bumper pressed while one still is. The
            # executive may see it a little later in simulated time (up to
            # 0.3 s allowed), after a short tap is already over; or a few
            # steps earlier (0.05 s allowed), when the bumper message reaches
            # it before the /clock tick of the same step (another connection).
            before = [names for stamp, names in bumpers if stamp <= t - 0.3]
            around = [names for stamp, names in bumpers if t - 0.3 < stamp <= t + 0.05]
            return any(before[-1:] + around)

        for s, e in runs:
            self.assertTrue(pressed_at(s), (s, bumpers[-20:]))
            self.assertTrue(any(abs(t - s) < 0.05 for t in inhibited), ("not inhibited", s, inhibited))
            if e is not None and e < wander_end[0]:
                self.assertTrue(any(abs(t - e) < 0.05 for t in resumed), ("not resumed", e, resumed))

        # Always on the move, and inside the arena.
        moving = [(t, x, y) for t, x, y in truth if wander_start[0] <= t <= wander_end[0]]
        self.assertGreater(len(moving), duration)  # ground truth at tens of Hz
        for t, x, y in moving:
            self.assertLess(max(abs(x), abs(y)), 5.0, (t, x, y))
        # Moving: in every window it drives at least ~min_path metres (a
        # stalled rover drives none), and over the run it gets away from
        # where it started. A pocket of the arena may hold it for a while,
        # turning and backing off: that is moving, not stuck.
        start = wander_start[0]
        while start + window <= wander_end[0]:
            inside = [(x, y) for t, x, y in moving if start <= t <= start + window]
            path = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(inside, inside[1:]))
            self.assertGreater(path, min_path, ("stuck", start, inside[0]))
            start += window / 6
        _, x0, y0 = moving[0]
        self.assertGreater(max(math.hypot(x - x0, y - y0) for _, x, y in moving), 2.0)


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "bump_and_turn", BumpAndTurnTest)
