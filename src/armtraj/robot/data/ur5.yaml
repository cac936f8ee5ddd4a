# Universal Robots UR5 (CB-series), standard DH. No spherical wrist (d5, d6 offsets): its IK goes
# through the general numerical solver. Units: m, rad, kg, kg*m^2.
name: ur5
description: Universal Robots UR5 (CB3), 6R arm with offset wrist, 5 kg payload
sources:
  kinematics: "Universal Robots, 'DH parameters for calculations of kinematics and dynamics' (UR5: d1 0.089159, a2 -0.425, a3 -0.39225, d4 0.10915, d5 0.09465, d6 0.0823)"
  masses: "Universal Robots, same page: link masses 3.7, 8.393, 2.275, 1.219, 1.219, 0.1879 kg and centres of mass in the DH link frames"
  inertia: "not published by Universal Robots for the UR5: approximated here as uniform solid cylinders (radius 0.06 m for links 1-3, 0.045 m for links 4-5, 0.0375 m for link 6; lengths 0.15, 0.425, 0.39225, 0.12, 0.12, 0.0345 m), I = m(3r^2 + l^2)/12 across and m r^2/2 along the axis"
  joint_range: "UR5 technical specifications: +-360 deg on every joint"
  velocity: "UR5 technical specifications: 180 deg/s on every joint"
  acceleration: "no datasheet figure: left unset"
  jerk: "no datasheet figure: left unset"
  torque: "Universal Robots support, 'Max. joint torques': 150 N*m (size 3 joints: base, shoulder, elbow) and 28 N*m (size 1 joints: wrists)"
  joint_names: "Universal Robots' ROS 2 description and driver (Universal_Robots_ROS2_Description urdf/ur_macro.xacro, Universal_Robots_ROS2_Driver config/ur_controllers.yaml): shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint, the names its joint trajectory controller expects"
  drives: "rotor inertia, gear ratio and friction are not published: left ideal (0, 1, 0)"
convention: standard_dh
gravity: [0.0, 0.0, -9.81]
joints:
  - {name: shoulder_pan_joint,  a: 0.0,      alpha_deg: 90,  d: 0.089159, lower_deg: -360, upper_deg: 360, velocity_deg_s: 180, torque: 150,
     mass: 3.7,    com: [0.0, -0.02561, 0.00193],  inertia: [0.0102675, 0.00666, 0.0102675, 0.0, 0.0, 0.0]}
  - {name: shoulder_lift_joint, a: -0.425,   alpha_deg: 0,   d: 0.0,      lower_deg: -360, upper_deg: 360, velocity_deg_s: 180, torque: 150,
     mass: 8.393,  com: [0.2125, 0.0, 0.11336],    inertia: [0.0151074, 0.133886, 0.133886, 0.0, 0.0, 0.0]}
  - {name: elbow_joint,      a: -0.39225, alpha_deg: 0,   d: 0.0,      lower_deg: -360, upper_deg: 360, velocity_deg_s: 180, torque: 150,
     mass: 2.275,  com: [0.15, 0.0, 0.0265],       inertia: [0.004095, 0.0312168, 0.0312168, 0.0, 0.0, 0.0]}
  - {name: wrist_1_joint,     a: 0.0,      alpha_deg: 90,  d: 0.10915,  lower_deg: -360, upper_deg: 360, velocity_deg_s: 180, torque: 28,
     mass: 1.219,  com: [0.0, -0.0018, 0.01634],   inertia: [0.00207992, 0.00123424, 0.00207992, 0.0, 0.0, 0.0]}
  - {name: wrist_2_joint,     a: 0.0,      alpha_deg: -90, d: 0.09465,  lower_deg: -360, upper_deg: 360, velocity_deg_s: 180, torque: 28,
     mass: 1.219,  com: [0.0, 0.0018, 0.01634],    inertia: [0.00207992, 0.00123424, 0.00207992, 0.0, 0.0, 0.0]}
  - {name: wrist_3_joint,     a: 0.0,      alpha_deg: 0,   d: 0.0823,   lower_deg: -360, upper_deg: 360, velocity_deg_s: 180, torque: 28,
     mass: 0.1879, com: [0.0, 0.0, -0.001159],     inertia: [8.46959e-05, 8.46959e-05, 0.000132117, 0.0, 0.0, 0.0]}
