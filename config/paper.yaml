# Section 4 of Fei, Sun & Shi, "Robust Hierarchical Formation Control of UAVs via Neural-Based
# Observers": six heterogeneous UAVs on a climbing, rotating circle.  Units are SI unless a key
# says otherwise (_deg).  World frame, z up.
schema: 1
name: paper
description: Section 4 scenario, TSC controller, directed ring (UAV i listens to UAV i-1)

simulation:
  t_step: 0.001          # control step t_step [s]
  duration: 120.0        # [s]
  variant: tsc           # tsc (Algorithm 1 + Eq 40) | toc (Eqs 32-33)
  plant_substeps: 1      # RK4 sub-steps of the plant per control step
  record_every: 0.01     # timeseries.csv row period [s], a multiple of t_step
  bound_window: 20.0     # summary.json bounds: max over the last window [s]

gravity: 9.81            # g [m/s^2]

# Figure 2's topology is not in the paper's text.  Default: the directed ring in which UAV i
# receives from UAV i-1 (UAV 1 from UAV 6).  a_ij = 1 iff UAV i receives from UAV j.
graph:
  adjacency:
    - [0, 0, 0, 0, 0, 1]
    - [1, 0, 0, 0, 0, 0]
    - [0, 1, 0, 0, 0, 0]
    - [0, 0, 1, 0, 0, 0]
    - [0, 0, 0, 1, 0, 0]
    - [0, 0, 0, 0, 1, 0]
  pinning: [1, 1, 1, 1, 1, 1]   # b_i

# Eq (46): x^d_i = [r cos(w t + (i-1) dphi), r sin(w t + (i-1) dphi), z0 + c t], psi^d = yaw.
reference:
  radius: 3.0
  omega: 0.08
  phase_step_deg: 60
  z0: 0.5
  climb_rate: 0.15
  yaw: 0.0

# w_bar_i, per axis [x, y, z, roll, pitch, yaw]: amplitude sin(omega t + i phase_step).
disturbance:
  amplitude: [0.6, 0.8, 0.9, 0.1, 0.08, 0.06]
  omega: [0.3, 0.2, 0.2, 0.5, 0.6, 0.4]
  phase_step_deg: [30, 36, 45, -30, -36, -45]

# Table 2.  mass [kg], arm_length R [m], inertia J [N s^2/rad], drag K, yaw_coefficient v.
uavs:
  - {id: 1, mass: 2.08, arm_length: 0.29, inertia: [1.25, 1.24, 2.50], drag: 1.2e-2, yaw_coefficient: 5.1e-2, initial_position: [4.0, 1.0, 0.0]}
  - {id: 2, mass: 2.10, arm_length: 0.31, inertia: [1.23, 1.25, 2.52], drag: 1.3e-2, yaw_coefficient: 5.2e-2, initial_position: [1.0, 2.0, 0.0]}
  - {id: 3, mass: 2.11, arm_length: 0.30, inertia: [1.24, 1.24, 2.51], drag: 1.4e-2, yaw_coefficient: 4.9e-2, initial_position: [-2.0, -4.0, 0.0]}
  - {id: 4, mass: 2.10, arm_length: 0.32, inertia: [1.23, 1.26, 2.49], drag: 1.1e-2, yaw_coefficient: 5.1e-2, initial_position: [-4.0, -1.0, 0.0]}
  - {id: 5, mass: 2.09, arm_length: 0.34, inertia: [1.24, 1.23, 2.50], drag: 1.2e-2, yaw_coefficient: 4.8e-2, initial_position: [-1.5, -1.0, 0.0]}
  - {id: 6, mass: 2.12, arm_length: 0.33, inertia: [1.25, 1.26, 2.53], drag: 1.3e-2, yaw_coefficient: 5.3e-2, initial_position: [0.0, -1.0, 0.0]}

# High level, Eqs (10)-(18).
virtual_agent: {u_max: 0.2, tau_e: 0.5, psi_e: 0.05, c: 1.0, lambda: 2.0, k: 1.5, tau_u: 0.19, psi_u: 0.01}

# Eqs (19)-(23).  discretisation: forward_euler | held_rk4 | extrapolated_rk4 | semi_implicit.
# activation: identity (Section 2.3, phi = [x; v]) | norm_capped (not in paper; ||phi|| <= phi_max).
observer: {lambda: 2.0, c: 4.0, k: 4.0, eta1: 20.0, eta2: 0.5, discretisation: extrapolated_rk4, activation: identity}

position_loop: {lambda: 2.0, c: 2.0, k: 2.0}   # Eqs (28), (41)
attitude_loop: {lambda: 2.0, c: 4.0, k: 4.0}   # Eqs (36), (42)

# Algorithm 1 (TSC): t_diff in steps (the paper: t_diff = 10 t_step, Eq 39, kept if t_step changes),
# limits zeta_M [rad/s, rad/s^2]; TOC uses the same limits.
# algorithm1: intent (default) | literal (as printed, unstable; see README).
differentiator: {t_diff_steps: 10, zeta1_max: 0.2, zeta2_max: 0.1, algorithm1: intent}

introduction: {gamma1: 4.0, gamma2: 2.0}       # Eq (40)

# Eq (31)'s safety limits, all not in paper and inactive in the paper's flight (which tilts at most
# 7.1 deg): u_z floor [m/s^2], cos(phi) cos(theta) floor, and the commanded-tilt limit [deg] without
# which a UAV knocked 0.3 rad off level can diverge (docs/deviations.md, item 10).
guidance: {min_vertical_accel: 0.1, min_tilt_cosine: 0.2, max_tilt_deg: 20}

# The multi-process DDS runner (hfc_launch, hfc_plant, hfc_agent, hfc_monitor).
dds:
  domain: 0
  profiles: dds/hfc_profiles.xml   # relative to this file; FASTDDS_DEFAULT_PROFILES_FILE overrides it
  transport: shm                   # shm | udp (loopback): participant profile hfc_shm | hfc_udp
  ready_timeout: 30.0              # [s] the plant waits this long for every agent to be ready
  step_timeout: 10.0               # [s] a lockstep wait longer than this is an error
  # rebuild_after: [s] a flying agent cut off from the plant this long rebuilds its participant and
  #   rejoins; >= 1.5 x step_timeout, and 2 x step_timeout unless given
  realtime: false                  # false: lockstep (exact); true: paced to wall time
  rate_factor: 1.0                 # real-time speed-up
  rt_priority: 0                   # the plant's and agents' SCHED_FIFO priority 1-99 (needs CAP_SYS_NICE); 0: normal
