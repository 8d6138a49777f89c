# The Section 4 scenario on a bidirectional ring: UAV i receives from UAVs i-1 and i+1.
extends: paper.yaml
name: paper-bidirectional
description: Section 4 scenario, TSC, bidirectional ring
graph:
  adjacency:
    - [0, 1, 0, 0, 0, 1]
    - [1, 0, 1, 0, 0, 0]
    - [0, 1, 0, 1, 0, 0]
    - [0, 0, 1, 0, 1, 0]
    - [0, 0, 0, 1, 0, 1]
    - [1, 0, 0, 0, 1, 0]
