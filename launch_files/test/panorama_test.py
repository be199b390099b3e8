#!/usr/bin/env python3
"""rostest: the chapter-3 panorama mission (thesis 3.1.5,
missions/panorama_3_1_5_fixed.sstar) in the target field (panorama.test).
Asserted from the trace, the exceptions, the mirrors and the ground truth:

- the mission succeeds with no exception at all (no `speed == 0` violation
  while a W1 block runs, no failed behaviour);
- eight snapshots are taken, each after the mast turned 45 degrees more
  (TurnCamera between them), and the last panorama holds four;
- both landmarks are found, and the localisation is within 0.3 m of where
  the rover really is;
- the approach is done: GotoLandmark ends with the rover within 2.2 m of
  landmark A (1.5 m from the camera to its axis, by stereo), TrackLandmark
  stopped when it did (`within`);
- the panorama is published on `panorama` (latched, rgb8): one image per
  panorama assembled, the last of the size the Panorama representation says
  (four snapshots 45 degrees apart: 135 + 60 degrees at the camera's 554 px
  per radian), mostly covered.
"""
import math
import unittest

import rospy
import rostest
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image
from sstar_msgs.msg import (BehaviourStatus, ExceptionRecord, MissionStatus, RepresentationState,
                            TraceEvent)
from std_msgs.msg import String
from wait_util import mission_end, wait_for


def fields(rep):
    out = {}
    for f in rep.fields:
        out[f.name] = {0: f.boolean, 1: f.integer, 2: f.number, 3: f.text}.get(f.kind, f.text)
    return out


class PanoramaTest(unittest.TestCase):
    def test_the_panorama_mission(self):
        rospy.init_node("panorama_test")
        trace, statuses, exceptions, truth, reps = [], [], [], [None], {}
        at_goto_end = []

        def on_trace(e):
            trace.append(e)
            if (e.instance.endswith("GotoLandmark") and e.to_state == BehaviourStatus.SUCCEEDED and
                    e.from_state != BehaviourStatus.SUCCEEDED and truth[0]):
                at_goto_end.append(truth[0].pose.pose.position)

        subs = [rospy.Subscriber("/rover/trace", TraceEvent, on_trace, queue_size=1000),
                rospy.Subscriber("/rover/mission_status", MissionStatus, statuses.append),
                rospy.Subscriber("/rover/exceptions", ExceptionRecord, exceptions.append, queue_size=100)]
        for name in ("Panorama", "Localization", "A", "B"):
            subs.append(rospy.Subscriber("/rover/representations/" + name, RepresentationState,
                                         lambda m: reps.__setitem__(m.name, fields(m))))
        rospy.Subscriber("/rover/ground_truth", Odometry, lambda m: truth.__setitem__(0, m))
        panoramas = []
        rospy.Subscriber("/rover/panorama", Image, panoramas.append, queue_size=20)
        pub = rospy.Publisher("/rover/mission", String, queue_size=1, latch=True)
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0 and truth[0] is not None and
                                 all(s.get_num_connections() > 0 for s in subs[:3])))
        with open(rospy.get_param("~mission_file")) as f:
            pub.publish(String(f.read()))
        final = mission_end(statuses, timeout=400, trace=trace, exceptions=exceptions)
        self.assertIsNotNone(final, "the mission did not end")
        self.assertEqual(final.state, MissionStatus.SUCCEEDED, (final.state, final.diagnostics))
        # The last mirrors (each representation on its own connection).
        self.assertTrue(wait_for(lambda: reps.get("Panorama", {}).get("snapshots") == 4 and
                                 reps.get("Localization", {}).get("valid") and
                                 all(reps.get(n, {}).get("found") for n in ("A", "B")), timeout=30), reps)
        self.assertEqual([(e.kind, e.source, e.what) for e in exceptions], [])

        def ends(suffix):
            return [e for e in trace if e.instance.split("/")[-1].startswith(suffix) and
                    e.to_state == BehaviourStatus.SUCCEEDED and e.from_state != BehaviourStatus.SUCCEEDED]
        self.assertEqual(len(ends("TakeSnapshot")), 8)
        self.assertEqual(len(ends("TurnCamera")), 8)
        self.assertEqual(len(ends("FindLandmark")), 2)
        self.assertEqual(reps["Panorama"]["snapshots"], 4)
        for name in ("A", "B"):
            self.assertTrue(reps[name]["found"], name)
        loc = reps["Localization"]
        self.assertTrue(loc["valid"])
        p = truth[0].pose.pose.position
        self.assertLess(math.hypot(loc["x"] - p.x, loc["y"] - p.y), 0.3, (loc, p))
        # The approach.
        self.assertEqual(len(at_goto_end), 1)
        g = at_goto_end[0]
        self.assertLess(math.hypot(1.0 - g.x, 6.0 - g.y), 2.2, (g.x, g.y))
        track = [e for e in trace if e.instance.endswith("TrackLandmark") and e.to_state == BehaviourStatus.SUCCEEDED]
        goto = ends("GotoLandmark")
        self.assertTrue(track and goto)
        self.assertAlmostEqual(track[0].stamp.to_sec(), goto[0].stamp.to_sec(), delta=0.05)

        # The panorama's image: a new one for each of the eight snapshots
        # (published at the mirrors' rate: two close together may be one).
        pano = reps["Panorama"]
        self.assertTrue(wait_for(lambda: panoramas and panoramas[-1].width == pano["width"], timeout=10),
                        [(i.width, i.height) for i in panoramas])
        self.assertGreaterEqual(len(panoramas), 4)
        img = panoramas[-1]
        self.assertEqual(img.encoding, "rgb8")
        self.assertEqual(img.header.frame_id, "rover/odom")
        self.assertEqual((img.width, img.height), (pano["width"], pano["height"]))
        self.assertEqual(img.height, 480)
        self.assertAlmostEqual(img.width, math.radians(135 + 60) * 554.26, delta=10)
        self.assertEqual(img.step, 3 * img.width)
        self.assertEqual(len(img.data), img.step * img.height)
        # Covered (not black) on the horizon's row: the snapshots overlap there.
        row = img.data[240 * img.step:241 * img.step]
        black = sum(1 for u in range(img.width) if not any(row[3 * u:3 * u + 3]))
        self.assertLess(black, 0.02 * img.width, black)


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "panorama", PanoramaTest)
