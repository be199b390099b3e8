version: 1
name: e
instances:
  - {behaviour: B_GoToTargetBehaviour, id: g, arguments: {target: RED_TARGET}, reactive: false, start: immediate, period: 0.5}
  - {behaviour: B_TurnCameraBehaviour, arguments: {angle: "90 deg"}}
initialise: [CurrentTarget]
until: "!(CurrentTarget.acquired == 1) && (MIN_PROXIMITY < 0.2 || TargetList.count >= 3)"
