# Hard cases of approximation zones (tests/test_zones.py): seeded random chains that once
# failed, exceeded a limit or took minutes, each planned and densely checked. expect.kinds:
# what each zone became (cartesian, joint, stop), in move order; compare_stops (default true):
# an optimal or trapezoid chain is also planned with stops, and must not be much slower.

- name: random_chain_seed_3
  why: "a 0.05 mm LIN that turns the tool by about 90 deg, then a zone: the IK cannot follow the zone curve, so the corner is a stop"
  kinds: [stop]
  program: |
    robot: puma560
    limits: {joint_velocity: 1.5, joint_acceleration: 4.0, tool_speed: 0.6, tool_acceleration: 3.0}
    start: {joints_deg: [0, 45, -180, 0, 45, 0]}
    profile: quintic
    moves:
      - lin: {xyz: [0.5963, -0.1501, -0.0144], rpy_deg: [0, 87.33, 0]}
        blend: z200
        blend_angle_deg: 22.3
        blend_joint_deg: 8.4
      - lin: {xyz: [0.5327, -0.0277, -0.0026]}

- name: random_chain_seed_28
  why: "the same start, a pure reorientation between a LIN and a PTP (stops), then joint zones of 0.5 mm and a trapezoid chain"
  kinds: [stop, stop, stop, joint, joint, cartesian]
  program: |
    robot: puma560
    limits: {joint_velocity: 1.5, joint_acceleration: 4.0, tool_speed: 0.6, tool_acceleration: 3.0}
    start: {joints_deg: [0, 45, -180, 0, 45, 0]}
    profile: trapezoid
    moves:
      - lin: {xyz: [0.5963, -0.1501, -0.0144], rpy_deg: [0, 83.18, 0]}
        blend: z50
      - lin: {xyz: [0.5756, -0.0683, 0.0436]}
        blend: 0.2
        blend_angle_deg: 28.9
      - lin: {xyz: [0.5756, -0.0683, 0.0436], rpy_deg: [0, 75.95, 0]}
        blend: 0.0005
      - ptp: {xyz: [0.4637, 0.0939, -0.0243]}
        blend: z50
      - ptp: {xyz: [0.5941, 0.1843, -0.1028]}
        blend: z100
      - lin: {xyz: [0.624, 0.1876, -0.1614]}
        blend: z5
      - lin: {xyz: [0.5396, -0.1229, 0.0528]}

- name: random_chain_seed_82
  why: "a trapezoid chain of PTP, CIRC and LIN with 0.5 mm joint zones and orientation and joint zones: every stretch keeps its own classic bounds"
  kinds: [joint, joint, joint, joint, cartesian, joint, joint]
  program: |
    robot: puma560
    limits: {joint_velocity: 1.5, joint_acceleration: 4.0, tool_speed: 0.6, tool_acceleration: 3.0}
    start: {joints_deg: [0, 45, -180, 0, 45, 0]}
    profile: trapezoid
    moves:
      - ptp: {joints_deg: [13.17, 36.72, -185.84, 13.57, 34.34, 0.54]}
        blend: 0.0005
        blend_joint_deg: 3.0
      - circ: {via: {xyz: [0.5286, -0.0244, -0.0283]}, to: {xyz: [0.5294, 0.1039, -0.0924]}}
        blend: z50
      - ptp: {joints_deg: [3.37, 34.41, -171.03, -13.82, 37.94, 2.11]}
        blend: z10
        blend_angle_deg: 23.1
      - ptp: {xyz: [0.467, 0.0158, 0.0249]}
        blend: z5
        blend_joint_deg: 9.7
      - circ: {via: {xyz: [0.497, 0.055, -0.0804]}, to: {xyz: [0.5417, 0.1612, -0.0954]}}
        blend: z10
      - lin: {xyz: [0.5342, 0.239, -0.1437]}
        blend: z100
        blend_angle_deg: 27.9
      - ptp: {xyz: [0.5468, -0.1106, -0.0417]}
        blend: 0.0005
        blend_angle_deg: 25.3
      - ptp: {joints_deg: [-3.69, 42.69, -167.67, -2.67, 32.88, 3.68]}

- name: random_chain_seed_96
  why: "a quintic chain with a 0.5 mm zone at a sharp corner and a pure reorientation at the end (a stop)"
  kinds: [joint, joint, joint, joint, joint, stop]
  program: |
    robot: puma560
    limits: {joint_velocity: 1.5, joint_acceleration: 4.0, tool_speed: 0.6, tool_acceleration: 3.0}
    start: {joints_deg: [0, 45, -180, 0, 45, 0]}
    profile: quintic
    moves:
      - circ: {via: {xyz: [0.6205, -0.0615, -0.0779]}, to: {xyz: [0.5674, 0.0193, -0.022]}}
        blend: z100
        blend_joint_deg: 3.6
      - ptp: {joints_deg: [-10.3, 46.74, -175.15, -1.41, 30.35, -13.87]}
        blend: z10
      - lin: {xyz: [0.5264, 0.1355, -0.1108]}
        blend: 0.0005
        blend_angle_deg: 2.6
      - ptp: {xyz: [0.5532, -0.0563, 0.0456]}
        blend: z200
      - ptp: {xyz: [0.5125, 0.1119, 0.0788]}
        blend: z10
      - lin: {xyz: [0.5725, -0.0072, 0.0374]}
        blend: 0.0005
      - lin: {xyz: [0.5725, -0.0072, 0.0374], rpy_deg: [0, 77.20, 0]}
- name: ur5_torque_limits_and_per_move_speed
  why: "the UR5 with its torque limits and a slower CIRC in a chain: the piecewise torque rows depend on the whole sample set"
  kinds: [joint, cartesian]
  compare_stops: false  # the UR5's numerical IK makes a second plan cost seconds
  program: |
    robot: ur5
    limits: {joint_velocity: 1.5, joint_acceleration: 4.0, tool_speed: 0.8, tool_acceleration: 4.0}
    start: {joints_deg: [0, -90, 90, -90, -90, 0]}
    profile: optimal
    moves:
      - ptp: {xyz: [-0.3884, -0.2143, 0.4357]}
        blend: z20
      - circ: {via: {xyz: [-0.5357, -0.1495, 0.5163]}, to: {xyz: [-0.5092, 0.028, 0.5295]}}
        speed: 0.40
        blend: z100
      - lin: {xyz: [-0.5951, 0.0129, 0.3497]}
