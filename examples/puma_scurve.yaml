# Jerk-limited moves: the S-curve (double S) along each move's path, under joint velocity,
# acceleration and jerk limits and a tool speed limit. The accelerations are continuous and
# start and end at 0; the dense check counts any step of them as its size over the check step.
name: puma_scurve
robot: puma560
limits:
  joint_velocity_deg_s: [60, 50, 60, 120, 120, 180]
  joint_acceleration_deg_s2: [120, 100, 120, 240, 240, 360]
  joint_jerk_deg_s3: [600, 500, 600, 1200, 1200, 1800]
  tool_speed: 0.5
profile: scurve
period: 0.004
start: {joints_deg: [0, 45, -180, 0, 45, 0]}
moves:
  - ptp: {joints_deg: [20, 30, -170, 0, 50, 0]}
    name: joint target
  - lin: {xyz: [0.45, 0.10, -0.10]}
    name: straight line, orientation held
  - circ: {via: {xyz: [0.52, 0.05, -0.02]}, to: {xyz: [0.55, -0.10, 0.00]}}
    name: arc through a via point
  - ptp: {joints_deg: [0, 45, -180, 0, 45, 0]}
    profile: quintic
    name: home on a quintic lengthened to the jerk limits
