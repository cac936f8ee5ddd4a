# Pick and place on the PUMA 560: from the pick (a stop) up, over a fence by an arc, down to the
# place (a stop) and back, every other corner blended (z100, reduced to half of the shorter
# neighbour where a move is short: see the zone table of the report). The same program with
# `blend: fine` stops at every point: tests/test_zones.py and benchmarks/bench_zones.py compare
# the two. The start is the pick pose (tool pointing down), by IK: (0.45, -0.20, -0.25) m.
name: puma_pick_place
robot: puma560
limits:
  joint_velocity_deg_s: [80, 80, 80, 150, 150, 200]
  joint_acceleration_deg_s2: [200, 200, 200, 400, 400, 500]
  tool_speed: 0.8
  tool_acceleration: 4.0
profile: optimal
period: 0.004
blend: z100
start: {joints_deg: [-6.222049, 24.022898, -191.390102, 0, -12.632796, 173.777951]}
moves:
  - lin: {xyz: [0.45, -0.20, -0.10]}
    name: retreat from pick
  - lin: {xyz: [0.50, -0.05, 0.0]}
    name: up to the fence
  - circ: {via: {xyz: [0.52, 0.025, 0.02]}, to: {xyz: [0.50, 0.10, 0.0]}}
    name: over the fence
  - lin: {xyz: [0.45, 0.25, -0.10]}
    name: above place
  - lin: {xyz: [0.45, 0.25, -0.25]}
    blend: fine
    name: place
  - lin: {xyz: [0.45, 0.25, -0.10]}
    name: retreat from place
  - lin: {xyz: [0.50, 0.10, 0.0]}
    name: up to the fence
  - circ: {via: {xyz: [0.52, 0.025, 0.02]}, to: {xyz: [0.50, -0.05, 0.0]}}
    name: back over the fence
  - lin: {xyz: [0.45, -0.20, -0.10]}
    name: above pick
  - lin: {xyz: [0.45, -0.20, -0.25]}
    name: pick
