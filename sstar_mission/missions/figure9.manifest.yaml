# The abstract catalog of the thesis's figure 9 (5.1.6): behaviours B1..B15
# and representations R1..R4, as the figure names them. B12 and B13 are the
# ensure behaviours of its while block, so they run until stopped; B14 and
# B15 are prohibited there. The format is in docs/catalog.md.

representations:
  - {name: R1, fields: [{name: value, type: double}]}
  - {name: R2, fields: [{name: value, type: double}]}
  - {name: R3, fields: [{name: value, type: double}]}
  - {name: R4, fields: [{name: value, type: double}]}

behaviours:
  - {name: B1, termination: terminating}
  - {name: B2, termination: terminating}
  - {name: B3, termination: terminating}
  - {name: B4, termination: terminating}
  - {name: B5, termination: terminating}
  - {name: B6, termination: terminating}
  - {name: B7, termination: terminating}
  - {name: B8, termination: terminating}
  - {name: B9, termination: terminating}
  - {name: B10, termination: terminating}
  - {name: B11, termination: terminating}
  - {name: B12, termination: continuous}
  - {name: B13, termination: continuous}
  - {name: B14, termination: terminating}
  - {name: B15, termination: terminating}
