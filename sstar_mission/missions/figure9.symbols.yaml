# The values of the thesis's figure 9 (5.1.6): plain numbers without a unit,
# compared with R1 and R2 in the ensure predicate. See docs/catalog.md.

symbols:
  - {name: V1, number: 1.0}
  - {name: V2, number: 2.0}
