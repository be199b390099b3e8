# The status of a mission handled by the executive: compiling, rejected,
# running or ended, with its progress.
#
# Published by the executive node (sstar_mission) on every change, and
# carried in the ExecuteMission action feedback and result.

# Mission states.
uint8 IDLE=0        # no mission
uint8 COMPILING=1   # the mission source is being compiled
uint8 REJECTED=2    # compilation failed; see diagnostics
uint8 RUNNING=3     # the mission network is running
uint8 SUCCEEDED=4   # the mission ended successfully
uint8 FAILED=5      # the mission ended with a failure (see exceptions)
uint8 ABORTED=6     # the mission was aborted by the executive (e.g. a runtime error)
uint8 PREEMPTED=7   # the mission was cancelled or replaced by a new goal

Header header             # stamp: time of this status; frame_id unused ("")
string mission            # mission name (the goal's `name`)
uint64 mission_id         # id of the mission, unique for the executive's lifetime, from 1 (0 = none)
uint8 state               # one of the mission state constants above
Diagnostic[] diagnostics  # compiler diagnostics (errors, warnings, notes)
float32 progress          # 0..1: fraction of the mission's behaviour instances that have ended
uint32 instances_total    # number of behaviour instances in the mission
uint32 instances_ended    # number of them that have ended (SUCCEEDED or FAILED)
string[] running          # ids of the instances RUNNING now
string[] phases           # ids of the phases around the running instances, outermost first
string[] whiles           # ids of the while blocks executing now, outermost first
uint32 exceptions         # number of exceptions raised so far
string message            # human-readable summary of the status; may be empty
uint64 trace_seq           # `seq` of the last TraceEvent the executive published before this
                           # status (0 = none yet). Topics arrive independently: a subscriber
                           # has every transition up to this status once it has the TraceEvent
                           # with this seq (e.g. a mission's last ones, after its end status)
