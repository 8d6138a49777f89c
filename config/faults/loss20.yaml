# Section 4 with 20 % i.i.d. loss on every edge of the graph (virtual errors), seeded.
extends: ../paper.yaml
name: paper-loss20
description: Section 4, 20 % i.i.d. loss of virtual errors on every edge
faults:
  seed: 7
  stale_after: 0.5      # [s] a neighbour error older than this drops out of Eq (14)
  edges:
    - {edge: all, drop: 0.2}
