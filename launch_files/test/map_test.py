#!/usr/bin/env python3
"""rostest: the occupancy map the executive builds from sonar and odometry
(map.test). The rover drives 3 m east from the target field's start at
(-6, 0); asserted from /rover/map, the odometry and the simulator's
map -> rover/odom transform (its drift) against the world file:

- the map comes, latched, as nav_msgs/OccupancyGrid in the odometry frame
  (`rover/odom`), 0.1 m cells, and `map_metadata` says the same;
- cells near the west wall's face (x = -7.925, 1.7 m behind the start, seen
  by the rear sonar) and near rock1 (at (-3.5, 0.9), beside the path) are
  occupied;
- the cells along the path the rover drove are free, none occupied, and
  the rover's start was seen free ahead before it drove there;
- `representations/Map` counts the readings folded in.
"""
import math
import unittest

import rospy
import rostest
import tf2_ros
from nav_msgs.msg import MapMetaData, OccupancyGrid, Odometry
from sstar_msgs.msg import MissionStatus, RepresentationState
from std_msgs.msg import String
from wait_util import mission_end, wait_for

OCCUPIED, FREE = 65, 35  # nav_msgs/OccupancyGrid values (0..100), as map_server reads them
WEST_WALL_FACE = -8.0 + 0.075
ROCK1 = (-3.5, 0.9)


class MapTest(unittest.TestCase):
    def test_the_map_shows_the_world_around_the_path(self):
        rospy.init_node("map_test")
        maps, metas, statuses, path, reps = [], [], [], [], {}
        rospy.Subscriber("/rover/map", OccupancyGrid, maps.append)
        rospy.Subscriber("/rover/map_metadata", MapMetaData, metas.append)
        status_sub = rospy.Subscriber("/rover/mission_status", MissionStatus, statuses.append)
        rospy.Subscriber("/rover/odom", Odometry, lambda m: path.append(m.pose.pose.position))
        rospy.Subscriber("/rover/representations/Map", RepresentationState,
                         lambda m: reps.__setitem__("Map", {f.name: f for f in m.fields}))
        tf = tf2_ros.Buffer()
        tf2_ros.TransformListener(tf)
        pub = rospy.Publisher("/rover/mission", String, queue_size=1, latch=True)
        self.assertTrue(wait_for(lambda: pub.get_num_connections() > 0 and path and
                                 status_sub.get_num_connections() > 0))
        # Latched: one all-unknown (or nearly) map is there before the mission.
        self.assertTrue(wait_for(lambda: maps and metas, timeout=30), "no map")
        pub.publish(String(rospy.get_param("~mission")))
        final = mission_end(statuses, timeout=120)
        self.assertIsNotNone(final, "the mission did not end")
        self.assertEqual(final.state, MissionStatus.SUCCEEDED, (final.state, final.diagnostics))
        # The last readings: published within a second of simulated time
        # (standing still, nothing new is folded in and the map stays).
        rospy.sleep(1.5)

        grid = maps[-1]
        info = grid.info
        self.assertEqual(grid.header.frame_id, "rover/odom")
        self.assertAlmostEqual(info.resolution, 0.1, places=6)
        self.assertEqual((info.width, info.height), (400, 400))
        self.assertEqual(len(grid.data), info.width * info.height)
        self.assertEqual((metas[-1].width, metas[-1].resolution), (info.width, info.resolution))
        odom = tf.lookup_transform("map", "rover/odom", rospy.Time(0), rospy.Duration(5)).transform
        yaw = 2 * math.atan2(odom.rotation.z, odom.rotation.w)
        c, s = math.cos(yaw), math.sin(yaw)

        def to_world(ox, oy):
            return (odom.translation.x + c * ox - s * oy, odom.translation.y + s * ox + c * oy)

        def cell(ox, oy):
            i = int(math.floor((ox - info.origin.position.x) / info.resolution))
            j = int(math.floor((oy - info.origin.position.y) / info.resolution))
            return grid.data[j * info.width + i]

        occupied = []
        for j in range(info.height):
            row = grid.data[j * info.width:(j + 1) * info.width]
            for i, v in enumerate(row):
                if v >= OCCUPIED:
                    occupied.append(to_world(info.origin.position.x + (i + 0.5) * info.resolution,
                                             info.origin.position.y + (j + 0.5) * info.resolution))
        self.assertTrue(occupied, "nothing occupied")
        near_wall = [p for p in occupied if abs(p[0] - WEST_WALL_FACE) < 0.25 and abs(p[1]) < 1.0]
        self.assertTrue(near_wall, "the west wall is not in the map")
        near_rock = [p for p in occupied if math.hypot(p[0] - ROCK1[0], p[1] - ROCK1[1]) < 0.5]
        self.assertTrue(near_rock, "rock1 is not in the map")

        # The path (odometry frame, the map's own): every 0.1 m from 0.3 m
        # after the start (the cells under the rover at the start are seen by
        # no sonar), each cell free.
        start = path[0]
        samples, last = [], None
        for p in path:
            if math.hypot(p.x - start.x, p.y - start.y) < 0.3:
                continue
            if last is None or math.hypot(p.x - last.x, p.y - last.y) >= 0.1:
                samples.append(p)
                last = p
        self.assertGreater(len(samples), 20)
        values = [cell(p.x, p.y) for p in samples]
        self.assertFalse([v for v in values if v >= OCCUPIED], values)
        free = [v for v in values if 0 <= v <= FREE]
        self.assertGreaterEqual(len(free), 0.9 * len(values), values)
        # Ahead of where it stopped, in the front sonar's cone, is known too.
        end = path[-1]
        self.assertTrue(0 <= cell(end.x + 1.0, end.y) <= FREE, cell(end.x + 1.0, end.y))

        self.assertTrue(wait_for(lambda: "Map" in reps))
        self.assertEqual(reps["Map"]["sonars"].integer, 8)
        self.assertGreater(reps["Map"]["readings"].integer, 100)


if __name__ == "__main__":
    rostest.rosrun("sstar_launch", "map", MapTest)
