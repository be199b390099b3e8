#!/usr/bin/env python3
"""rostest: the sim node refuses a bad world file, a bad rover description and
a bad ~robots list, printing every problem with its place, and exits 1
(sim_errors.test)."""
import os
import subprocess
import tempfile
import unittest

import rosparam
import rostest

COUNT = [0]


def run_sim(**params):
    """Runs the sim node with these private parameters (set on the parameter
    server: command-line `_name:=` values cannot be lists); returns (exit
    status, output)."""
    COUNT[0] += 1
    name = "sim_under_test_%d" % COUNT[0]
    for key, value in params.items():
        rosparam.set_param_raw("/%s/%s" % (name, key), value)
    done = subprocess.run(["rosrun", "sstar_sim", "sim", "__name:=" + name], capture_output=True, text=True,
                          timeout=60)
    return done.returncode, done.stdout + done.stderr


class SimErrorsTest(unittest.TestCase):
    def test_world_errors_are_all_reported(self):
        with tempfile.TemporaryDirectory() as d:
            world = os.path.join(d, "bad.world.yaml")
            with open(world, "w") as f:
                f.write("version: 1\nname: bad\nground: {size: [10, 10]}\nobjects:\n"
                        "  - {type: sphere, x: 1, y: 1, radius: -2}\n"
                        "  - {type: cubee, x: 2, y: 2}\n")
            status, out = run_sim(world=world)
            self.assertEqual(status, 1, out)
            self.assertIn("bad.world.yaml:5:", out)
            self.assertIn("bad.world.yaml:6:", out)

    def test_missing_world(self):
        status, out = run_sim(world="/nonexistent/x.world.yaml")
        self.assertEqual(status, 1, out)
        self.assertIn("/nonexistent/x.world.yaml", out)

    def test_bad_rover_description(self):
        with tempfile.TemporaryDirectory() as d:
            urdf = os.path.join(d, "bad.urdf")
            with open(urdf, "w") as f:
                f.write('<robot name="r"><link name="base_link"/></robot>')
            # A rover the world does not describe takes ~urdf.
            status, out = run_sim(urdf=urdf, rover_count=1, robots=[])
            self.assertEqual(status, 1, out)
            self.assertIn("left_wheel_joint", out)
            # A refused description is not published for other nodes.
            self.assertFalse(rosparam.get_param("/").get("rover1", {}).get("robot_description"))

    def test_bad_robots_list(self):
        status, out = run_sim(robots=[{"x": 1}])
        self.assertEqual(status, 1, out)
        self.assertIn("~robots[0] must be a map with a 'name'", out)


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "sim_errors_test", SimErrorsTest)
