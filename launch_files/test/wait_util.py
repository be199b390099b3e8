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
