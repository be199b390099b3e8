# One status transition of a behaviour instance in the executive's trace.
#
# Published by the executive node (sstar_mission) for every transition, in
# order; a gap in `seq` means events were lost.

uint64 seq          # event sequence number, from 1, contiguous over the executive's lifetime
                    # (its own supporting and default behaviours' events included)
time stamp          # when the transition happened
string instance     # behaviour instance id (see BehaviourStatus.instance)
uint8 from_state    # state before the transition (a BehaviourStatus state constant)
uint8 to_state      # state after the transition (a BehaviourStatus state constant)
uint32 inhibitions  # the instance's inhibition counter after the transition
string note         # why it happened (e.g. the rule that fired); may be empty
