#!/usr/bin/env python3
"""rostest: the executive with the simulator, under simulated time
(executive.test). Missions on the topic and the action, a malformed mission
while one runs, cancel, a replaced mission's inhibitions, late subscribers."""
import json
import math
import subprocess
import tempfile
import unittest

import actionlib
import rospy
import rostest
from nav_msgs.msg import Odometry
from sstar_msgs.msg import (BehaviourStatus, BehaviourStatusArray, ExecuteMissionAction, ExecuteMissionGoal,
                            MissionStatus, RepresentationState, TraceEvent)
from std_msgs.msg import String
from visualization_msgs.msg import MarkerArray
from wait_util import wait_for


class ExecutiveTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("executive_test")
        cls.statuses, cls.traces, cls.states = [], [], []
        cls.odom = None
        rospy.Subscriber("/rover/mission_status", MissionStatus, cls.statuses.append)
        rospy.Subscriber("/rover/trace", TraceEvent, cls.traces.append)
        rospy.Subscriber("/rover/network_state", BehaviourStatusArray, cls.states.append)
        rospy.Subscriber("/rover/ground_truth", Odometry, lambda m: setattr(cls, "odom", m))
        cls.mission = rospy.Publisher("/rover/mission", String, queue_size=10)
        assert wait_for(lambda: cls.mission.get_num_connections() > 0 and cls.odom is not None)
        cls.client = actionlib.SimpleActionClient("/rover/execute_mission", ExecuteMissionAction)
        assert cls.client.wait_for_server(rospy.Duration(60))

    def last_status(self, mission_id=None):
        for s in reversed(self.statuses):
            if mission_id is None or s.mission_id == mission_id:
                return s
        return None

    def publish(self, text):
        """Publishes a mission; returns its status once the executive has answered."""
        before = max([s.mission_id for s in self.statuses] + [0])
        self.mission.publish(String(text))
        self.assertTrue(wait_for(lambda: any(s.mission_id > before and s.state != MissionStatus.COMPILING
                                             for s in self.statuses)))
        return [s for s in self.statuses if s.mission_id > before][0]

    def position(self):
        p = self.odom.pose.pose.position
        return p.x, p.y

    def test_1_a_mission_on_the_topic_runs_and_reports_completion(self):
        x0, y0 = self.position()
        s = self.publish("start move forward (0.5); turn (90) end")
        self.assertEqual(s.state, MissionStatus.RUNNING, s.message)
        self.assertEqual(s.instances_total, 2)
        self.assertTrue(wait_for(lambda: self.last_status(s.mission_id).state == MissionStatus.SUCCEEDED))
        done = self.last_status(s.mission_id)
        self.assertEqual(done.instances_ended, 2)
        self.assertAlmostEqual(done.progress, 1.0)
        x1, y1 = self.position()
        self.assertAlmostEqual(math.hypot(x1 - x0, y1 - y0), 0.5, delta=0.05)
        # The end status counts the trace up to the mission's last transitions
        # (which may arrive after it, on their own connection).
        self.assertGreater(done.trace_seq, 0)
        self.assertTrue(wait_for(lambda: self.traces and self.traces[-1].seq >= done.trace_seq))
        turn_end = [t.seq for t in self.traces
                    if t.instance == "Turn" and t.to_state == BehaviourStatus.SUCCEEDED]
        self.assertTrue(turn_end and turn_end[0] <= done.trace_seq, (turn_end, done.trace_seq))
        # The trace shows both instances running and ending, in order.
        ends = [t.instance for t in self.traces if t.to_state == BehaviourStatus.SUCCEEDED]
        self.assertLess(ends.index("MoveForward"), ends.index("Turn"))
        seqs = [t.seq for t in self.traces]
        self.assertEqual(seqs, list(range(seqs[0], seqs[0] + len(seqs))))

    def test_2_a_malformed_mission_while_one_runs_is_diagnosed_and_changes_nothing(self):
        running = self.publish("start move forward (2) end")
        self.assertEqual(running.state, MissionStatus.RUNNING)
        self.assertTrue(wait_for(lambda: "MoveForward" in self.last_status(running.mission_id).running))
        text = "start\n  move forwrd (1)\nend\n"
        bad = self.publish(text)
        # The trace so far: MoveForward (2 m, about 7 s) is still running.
        n = len(self.traces)
        self.assertEqual(bad.state, MissionStatus.REJECTED)
        self.assertTrue(bad.diagnostics)
        self.assertEqual((bad.diagnostics[0].file, bad.diagnostics[0].line, bad.diagnostics[0].column),
                         ("mission", 2, 3))
        # Exactly what the command-line tool prints for the same text.
        with tempfile.TemporaryDirectory() as d:
            subprocess.run(["bash", "-c", "cd %s && cat > mission" % d], input=text, text=True, check=True)
            tool = subprocess.run(["rosrun", "sstar_mission", "sstar_missionc", "check", "--robot", "mission"], cwd=d,
                                  capture_output=True, text=True)
        self.assertEqual(tool.returncode, 1)
        self.assertEqual(bad.message, tool.stderr)
        # The running mission goes on, and so does its trace, to MoveForward's end.
        self.assertEqual(self.last_status().mission_id, running.mission_id)
        self.assertTrue(wait_for(lambda: self.last_status(running.mission_id).state == MissionStatus.SUCCEEDED))
        done = self.last_status(running.mission_id)
        self.assertTrue(wait_for(lambda: self.traces and self.traces[-1].seq >= done.trace_seq))
        self.assertIn(("MoveForward", BehaviourStatus.SUCCEEDED),
                      [(t.instance, t.to_state) for t in self.traces[n:]])

    def test_3_the_action_reports_feedback_and_a_result(self):
        feedback = []
        goal = ExecuteMissionGoal(name="action mission", text="start move forward (0.4); wait (1) end")
        self.client.send_goal(goal, feedback_cb=feedback.append)
        self.assertTrue(self.client.wait_for_result(rospy.Duration(120)))
        result = self.client.get_result()
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.SUCCEEDED)
        self.assertEqual(result.outcome, MissionStatus.SUCCEEDED)
        self.assertEqual(result.status.mission, "action mission")
        self.assertEqual(result.status.instances_ended, 2)
        # 0.4 m at 0.3 m/s (slowing down at the end), then 1 s of waiting.
        self.assertGreater(result.duration, 2.3)
        self.assertLess(result.duration, 5.0)  # with room for a loaded machine's stalls
        self.assertTrue(feedback)
        self.assertTrue(any("MoveForward" in f.running for f in feedback))
        self.assertTrue(any(0 < f.progress < 1 for f in feedback))

    def test_4_cancel_stops_the_action_mission(self):
        feedback = []
        goal = ExecuteMissionGoal(name="long", text="start move forward (30) end")
        self.client.send_goal(goal, feedback_cb=feedback.append)
        self.assertTrue(wait_for(lambda: any("MoveForward" in f.running for f in feedback)))
        self.client.cancel_goal()
        self.assertTrue(self.client.wait_for_result(rospy.Duration(60)))
        self.assertEqual(self.client.get_state(), actionlib.GoalStatus.PREEMPTED)
        self.assertEqual(self.client.get_result().outcome, MissionStatus.PREEMPTED)
        # Nothing of it runs any more.
        self.assertTrue(wait_for(lambda: self.states and not any(
            s.instance == "MoveForward" and s.state == BehaviourStatus.RUNNING for s in self.states[-1].statuses)))

    def test_5_a_late_subscriber_gets_the_representations(self):
        got = []
        rospy.Subscriber("/rover/representations/Pose", RepresentationState, got.append)
        self.assertTrue(wait_for(lambda: got, 30))
        fields = {f.name: f for f in got[0].fields}
        self.assertEqual(got[0].type, "Pose")
        self.assertIn("x", fields)
        self.assertGreater(got[0].version, 0)
        status = []
        rospy.Subscriber("/rover/status/executive/Collide", BehaviourStatus, status.append)
        self.assertTrue(wait_for(lambda: status, 30))
        self.assertEqual(status[0].behaviour, "Collide")
        # The rviz markers: every one with a frame (rviz drops those without,
        # DELETEALL included), the mission's text above the rover.
        markers = []
        rospy.Subscriber("/rover/network_markers", MarkerArray, markers.append)
        self.assertTrue(wait_for(lambda: markers, 30))
        self.assertEqual([m for m in markers[-1].markers if not m.header.frame_id], [])
        texts = [m.text for m in markers[-1].markers if m.ns == "running"]
        self.assertEqual(len(texts), 1)
        self.assertIn(self.last_status().mission, texts[0])

    def test_6_a_replaced_mission_leaves_no_inhibition_held(self):
        first = self.publish("while W { move forward (30); } ensure (!Collide())\nstart W end")
        self.assertEqual(first.state, MissionStatus.RUNNING, first.message)

        def collide(snapshot):
            return [s for s in snapshot.statuses if s.instance == "executive/Collide"][0]

        self.assertTrue(wait_for(lambda: self.states and collide(self.states[-1]).inhibitions == 1))
        # The next mission inhibits nothing: every counter must be back at zero.
        second = self.publish("start wait (2) end")
        self.assertEqual(second.state, MissionStatus.RUNNING)
        self.assertTrue(any(s.mission_id == first.mission_id and s.state == MissionStatus.PREEMPTED
                            for s in self.statuses))
        self.assertTrue(wait_for(lambda: collide(self.states[-1]).inhibitions == 0))
        snapshot = self.states[-1]
        self.assertEqual([s.instance for s in snapshot.statuses if s.inhibitions != 0], [])
        self.assertEqual(collide(snapshot).state, BehaviourStatus.ACTIVE)
        self.assertNotIn("W/MoveForward", [s.instance for s in snapshot.statuses])
        self.assertTrue(wait_for(lambda: self.last_status(second.mission_id).state == MissionStatus.SUCCEEDED))

    def test_7_the_trace_file_has_every_line_in_sequence(self):
        path = rospy.get_param("~trace_file")
        self.assertTrue(wait_for(lambda: open(path).read().count("\n") > 10, 10))
        lines = [json.loads(l) for l in open(path).read().splitlines()]
        self.assertEqual([l["seq"] for l in lines], list(range(1, len(lines) + 1)))
        events = {l["event"] for l in lines}
        self.assertTrue({"transition", "mission"} <= events, events)
        self.assertTrue(any(l["event"] == "mission" and l["state"] == "rejected" for l in lines))


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "executive", ExecutiveTest)
