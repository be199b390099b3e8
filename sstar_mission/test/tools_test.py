#!/usr/bin/env python3
"""The picture tools: sstar_timeline draws a trace (docs/trace.md) and
sstar_pictures draws a mission's graph and network. Run by tools.test."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.realpath(__file__))
SCRIPTS = os.path.join(HERE, "..", "scripts")
MISSIONS = os.path.join(HERE, "..", "missions")
import importlib.machinery  # noqa: E402
import importlib.util  # noqa: E402


def load_script(name):
    """A script without a .py suffix, imported as a module."""
    loader = importlib.machinery.SourceFileLoader(name, os.path.join(SCRIPTS, name))
    spec = importlib.util.spec_from_loader(name, loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


timeline = load_script("sstar_timeline")


def line(seq, t, event, **kw):
    d = {"seq": seq, "t": t, "event": event}
    d.update(kw)
    return json.dumps(d)


def transition(seq, t, inst, behaviour, frm, to, mission=1):
    return line(seq, t, "transition", mission_id=mission, instance=inst, behaviour=behaviour, **{"from": frm, "to": to},
                inhibitions=1 if to == "inhibited" else 0)


TRACE = [
    line(1, 0.0, "mission", mission_id=1, name="first", state="running", message=""),
    transition(2, 0.0, "A", "Go", "dormant", "running"),
    line(3, 1.0, "mission", mission_id=1, name="first", state="preempted", message=""),
    line(4, 1.0, "mission", mission_id=2, name="second", state="running", message=""),
    transition(5, 1.0, "start", "sstar::Start", "dormant", "succeeded", 2),
    transition(6, 1.0, "W1", "sstar::WhileEnsure", "dormant", "running", 2),
    transition(7, 1.0, "W1/B1", "Go", "dormant", "running", 2),
    transition(8, 2.0, "Collide", "Collide", "active", "running", 0),
    transition(9, 2.0, "W1/B1", "Go", "running", "inhibited", 2),
    transition(10, 2.5, "Collide", "Collide", "running", "active", 0),
    transition(11, 2.5, "W1/B1", "Go", "inhibited", "running", 2),
    line(12, 3.0, "exception", mission_id=2, exception_seq=1, kind="predicate-failed", source="W1", what="x>1",
         values={"x": 0.5}),
    transition(13, 4.0, "W1/B1", "Go", "running", "failed", 2),
    transition(14, 4.0, "W1", "sstar::WhileEnsure", "running", "succeeded", 2),
    line(15, 4.0, "mission", mission_id=2, name="second", state="failed", message=""),
]


class TimelineTest(unittest.TestCase):
    def test_chooses_the_last_mission_and_its_window(self):
        mid, name, t0, t1 = timeline.choose_mission([json.loads(x) for x in TRACE], None)
        self.assertEqual((mid, name, t0, t1), (2, "second", 1.0, 4.0))
        mid, name, t0, t1 = timeline.choose_mission([json.loads(x) for x in TRACE], 1)
        self.assertEqual((mid, t0, t1), (1, 0.0, 1.0))

    def test_segments_follow_the_transitions(self):
        events = [json.loads(x) for x in TRACE]
        rows = timeline.intervals(events, 2, 1.0, 4.0)
        self.assertNotIn("A", rows)  # mission 1's instance
        self.assertEqual(rows["W1/B1"]["segments"], [(1.0, 2.0, "running"), (2.0, 2.5, "inhibited"),
                                                     (2.5, 4.0, "running")])
        self.assertEqual(rows["W1/B1"]["failed"], [4.0])
        self.assertEqual(rows["Collide"]["segments"], [(2.0, 2.5, "running")])  # supporting: mission 0

    def test_blocks_from_ids_and_from_the_graph(self):
        blocks = {b[0]: b for b in timeline.blocks_from_ids(["W1/B1", "W1/P1/B2", "W1/P1/B3"])}
        self.assertEqual(sorted(blocks), ["W1", "W1/P1"])
        self.assertEqual(sorted(blocks["W1/P1"][3]), ["W1/P1/B2", "W1/P1/B3"])
        ir = {"nodes": [{"id": "W1", "kind": "while", "name": "W1", "members": ["W1/B1", "W1/P1"]},
                        {"id": "W1/B1", "kind": "behaviour"},
                        {"id": "W1/P1", "kind": "phase", "name": "P1", "members": ["W1/P1/B2"]},
                        {"id": "W1/P1/B2", "kind": "behaviour"}]}
        blocks = {b[0]: b for b in timeline.blocks_from_ir(ir)}
        self.assertEqual(blocks["W1"][1], "while")
        self.assertEqual(blocks["W1"][3], ["W1/B1", "W1/P1", "W1/P1/B2"])

    def test_draws_svg_and_png_and_skips_bad_lines(self):
        with tempfile.TemporaryDirectory() as d:
            trace = os.path.join(d, "trace.jsonl")
            with open(trace, "w") as f:
                f.write("\n".join(TRACE[:5] + ["not json", '{"no": "time"}'] + TRACE[5:]) + "\n")
            for ext in ("svg", "png"):
                out = os.path.join(d, "t." + ext)
                run = subprocess.run([sys.executable, os.path.join(SCRIPTS, "sstar_timeline"), trace, "-o", out],
                                     capture_output=True, text=True)
                self.assertEqual(run.returncode, 0, run.stderr)
                self.assertIn("trace.jsonl:6: not a JSON object", run.stderr)
                self.assertIn("trace.jsonl:7: not a trace line", run.stderr)
                self.assertIn("3 instances, 1 exceptions", run.stdout)  # W1, W1/B1, Collide; Start is not drawn
                self.assertGreater(os.path.getsize(out), 1000)
            with open(os.path.join(d, "t.svg")) as f:
                svg = f.read()
            self.assertIn("W1/B1 (Go)", svg)
            self.assertIn("#1 predicate-failed", svg)

    def test_unknown_mission_is_an_error(self):
        with tempfile.TemporaryDirectory() as d:
            trace = os.path.join(d, "trace.jsonl")
            with open(trace, "w") as f:
                f.write("\n".join(TRACE) + "\n")
            run = subprocess.run([sys.executable, os.path.join(SCRIPTS, "sstar_timeline"), trace, "-o",
                                  os.path.join(d, "x.svg"), "--mission", "7"], capture_output=True, text=True)
            self.assertNotEqual(run.returncode, 0)
            self.assertIn("no mission 7", run.stderr)


class PicturesTest(unittest.TestCase):
    def test_figure9_graph_and_network(self):
        with tempfile.TemporaryDirectory() as d:
            run = subprocess.run([sys.executable, os.path.join(SCRIPTS, "sstar_pictures"),
                                  os.path.join(MISSIONS, "figure9.sstar"), "-o", d,
                                  "--manifest", os.path.join(MISSIONS, "figure9.manifest.yaml"),
                                  "--symbols", os.path.join(MISSIONS, "figure9.symbols.yaml")],
                                 capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stderr)
            for name in ("figure9.ir.png", "figure9.net.png"):
                with open(os.path.join(d, name), "rb") as f:
                    self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            with open(os.path.join(d, "figure9.ir.dot")) as f:
                self.assertIn("digraph", f.read())

    def test_compile_errors_come_through(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "bad.sstar")
            with open(bad, "w") as f:
                f.write("start Nope(); end\n")
            run = subprocess.run([sys.executable, os.path.join(SCRIPTS, "sstar_pictures"), bad, "-o", d,
                                  "--manifest", os.path.join(MISSIONS, "figure9.manifest.yaml")],
                                 capture_output=True, text=True)
            self.assertEqual(run.returncode, 1)
            self.assertIn("bad.sstar:1:7: error: unknown behaviour 'Nope'", run.stderr)


class ToolsTest(TimelineTest, PicturesTest):
    """Both, for rostest.rosrun (it takes one test case class)."""


if __name__ == "__main__":
    import rostest
    rostest.rosrun("sstar_mission", "tools", ToolsTest)
