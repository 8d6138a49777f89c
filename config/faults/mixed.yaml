# Every fault kind at once, for the in-process/DDS agreement test: i.i.d. loss, bursts, a delay,
# blackouts on edges, and loss on command and state links.
extends: ../paper.yaml
name: paper-faults-mixed
description: Section 4 with every kind of injected fault
faults:
  seed: 11
  stale_after: 0.5
  command_timeout: 0.5
  edges:
    - {edge: all, drop: 0.05}
    - {edge: "3->4", p_good_bad: 0.01, p_bad_good: 0.2}
    - {edge: "5->6", delay_steps: 20}
    - {edge: "1->2", blackouts: [[2.0, 3.5]]}
  uavs:
    - {uav: 2, command: {drop: 0.1}}
    - {uav: 5, state: {drop: 0.05, blackouts: [[4.0, 4.5]]}}
    - {uav: 4, command: {blackouts: [[5.0, 6.0]]}}
