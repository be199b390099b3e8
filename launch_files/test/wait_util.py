"""Waiting in the rostests' Python tests (imported from the test scripts' folder)."""
import time

import rospy


def wait_for(predicate, timeout=90.0):
    """Waits (wall time) until predicate() holds; returns whether it did. A
    wait, not a timing assertion: the timeout only bounds a failing test."""
    end = time.time() + timeout
    while time.time() < end and not rospy.is_shutdown():
        if predicate():
            return True
        time.sleep(0.02)
    return predicate()


def mission_end(statuses, timeout):
    """Waits (wall time) until one of `statuses` (the MissionStatus messages a
    subscriber appends to a list) says the mission ended; returns that status,
    or None if none did within `timeout`."""
    from sstar_msgs.msg import MissionStatus
    ended = (MissionStatus.SUCCEEDED, MissionStatus.FAILED, MissionStatus.ABORTED,
             MissionStatus.REJECTED)
    wait_for(lambda: any(s.state in ended for s in statuses), timeout)
    return next((s for s in statuses if s.state in ended), None)
