# Section 4 with every input UAV 3 receives from the swarm blacked out from 10 s to 20 s: the virtual
# errors on each edge into UAV 3 (here only 2->3).  After stale_after UAV 2 drops out of UAV 3's
# Eq (14), and UAV 3 keeps tracking its own reference through its pinning term b_3; at 20 s it rejoins.
# Its own measurements (the state link) are not lost: see state_blackout_uav3.yaml for that.
extends: ../paper.yaml
name: paper-blackout-uav3
description: Section 4, every swarm input of UAV 3 blacked out for 10 s
faults:
  seed: 3
  edges:
    - {edge: "*->3", blackouts: [[10.0, 20.0]]}
