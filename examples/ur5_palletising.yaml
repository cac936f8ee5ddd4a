# UR5 palletising: two boxes from a conveyor onto a pallet, one layer on the other. Each cycle:
# approach the box, pick it (a stop), lift, an arc over to the pallet, approach, place (a stop),
# retreat and an arc back; every other corner is blended (z50, reduced where a move is short).
# The same program with `blend: fine` stops at every point: tests/test_zones.py and
# benchmarks/bench_zones.py compare the two.
name: ur5_palletising
robot: ur5
payload: {mass: 2.0, com: [0, 0, 0.05]}
limits:
  joint_acceleration_deg_s2: 300
  tool_speed: 1.0
  tool_acceleration: 4.0
profile: optimal
period: 0.008
blend: z50
start: {joints_deg: [0, -90, 90, -90, -90, 0]}
moves:
  - ptp: {xyz: [-0.500, -0.250, 0.270]}
    name: above the conveyor
  - lin: {xyz: [-0.500, -0.250, 0.190]}
    name: approach box 1
  - lin: {xyz: [-0.500, -0.250, 0.150]}
    blend: fine
    name: pick box 1
  - lin: {xyz: [-0.500, -0.250, 0.270]}
    name: lift box 1
  - circ: {via: {xyz: [-0.555, 0.025, 0.380]}, to: {xyz: [-0.450, 0.300, 0.220]}}
    name: over to place 1
  - lin: {xyz: [-0.450, 0.300, 0.140]}
    name: approach place 1
  - lin: {xyz: [-0.450, 0.300, 0.100]}
    blend: fine
    name: place box 1
  - lin: {xyz: [-0.450, 0.300, 0.220]}
    name: retreat from box 1
  - circ: {via: {xyz: [-0.555, 0.025, 0.380]}, to: {xyz: [-0.500, -0.250, 0.270]}}
    name: back to the conveyor
  - lin: {xyz: [-0.500, -0.250, 0.190]}
    name: approach box 2
  - lin: {xyz: [-0.500, -0.250, 0.150]}
    blend: fine
    name: pick box 2
  - lin: {xyz: [-0.500, -0.250, 0.270]}
    name: lift box 2
  - circ: {via: {xyz: [-0.555, 0.025, 0.380]}, to: {xyz: [-0.450, 0.300, 0.280]}}
    name: over to place 2
  - lin: {xyz: [-0.450, 0.300, 0.200]}
    name: approach place 2
  - lin: {xyz: [-0.450, 0.300, 0.160]}
    blend: fine
    name: place box 2
  - lin: {xyz: [-0.450, 0.300, 0.280]}
    name: retreat from box 2
  - circ: {via: {xyz: [-0.555, 0.025, 0.380]}, to: {xyz: [-0.500, -0.250, 0.270]}}
    name: back to the conveyor
