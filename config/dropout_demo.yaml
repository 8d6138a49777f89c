# The dropout demo: the Section 4 swarm under every kind of communication fault, one after another, so
# the console shows edges going STALE and recovering, held commands, the failsafe and restarts.
#   scripts/dropout_demo                  (or: build/bin/hfc_launch --config config/dropout_demo.yaml)
#   t  0-55 s  the formation converges (as in config/paper.yaml)
#   always     2 % i.i.d. loss on every edge, and bursts (Gilbert-Elliott) on 5->6
#   t 58-65 s  edge 2->3 blacked out: 2 drops out of UAV 3's Eq (14) after stale_after, then rejoins
#   t 68-69.5  UAV 4's command link blacked out: the plant holds its command, then the level failsafe;
#              the agent restarts its controller when commands are applied again
#   t 74-75.5  UAV 1's state link blacked out: its agent flies on the observer's prediction, then restarts
extends: paper.yaml
name: dropout-demo
description: Section 4 with dropouts on edges, a command link and a state link, one after another
simulation:
  duration: 100.0
  bound_window: 10.0     # summary.json bounds over 90-100 s: after every fault
faults:
  seed: 21
  stale_after: 0.5
  command_timeout: 0.5
  resync_after: 1.0
  edges:
    - {edge: all, drop: 0.02}
    - {edge: "5->6", p_good_bad: 0.002, p_bad_good: 0.01}
    - {edge: "2->3", blackouts: [[58.0, 65.0]]}
  uavs:
    - {uav: 4, command: {blackouts: [[68.0, 69.5]]}}
    - {uav: 1, state: {blackouts: [[74.0, 75.5]]}}
