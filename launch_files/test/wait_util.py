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


def mission_end(statuses, timeout, trace=None, exceptions=None):
    """Waits (wall time) until one of `statuses` (the MissionStatus messages a
    subscriber appends to a list) says the mission ended; returns that status,
    or None if none did within `timeout`.

    Each topic comes on its own connection, so the end status may arrive
    before the mission's last trace events and exception records. Given the
    lists their subscribers fill, it then also waits until `trace` has the
    event the status counts (its trace_seq) and `exceptions` as many records
    as it counts, and fails the test if they never come."""
    from sstar_msgs.msg import MissionStatus
    ended = (MissionStatus.SUCCEEDED, MissionStatus.FAILED, MissionStatus.ABORTED,
             MissionStatus.REJECTED)
    wait_for(lambda: any(s.state in ended for s in statuses), timeout)
    final = next((s for s in statuses if s.state in ended), None)
    if final is None:
        return None
    if trace is not None and final.trace_seq > 0:
        if not wait_for(lambda: trace and trace[-1].seq >= final.trace_seq, 30.0):
            raise AssertionError("the trace stops at seq %s; the end status counts %d events" %
                                 (trace[-1].seq if trace else "none", final.trace_seq))
    if exceptions is not None:
        if not wait_for(lambda: len(exceptions) >= final.exceptions, 30.0):
            raise AssertionError("%d exception records arrived; the end status counts %d" %
                                 (len(exceptions), final.exceptions))
    return final
