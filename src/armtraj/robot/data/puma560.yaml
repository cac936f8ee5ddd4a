# PUMA 560, standard DH (Corke's convention), base frame at the shoulder (d1 = 0).
# Units: m, rad, kg, kg*m^2; limits given with an explicit _deg suffix are in degrees.
name: puma560
description: Unimation PUMA 560, 6R arm with shoulder offset and spherical wrist
sources:
  kinematics: "P. Corke, Robotics Toolbox, mdl_puma560 / models.DH.Puma560: standard DH table, d1 = 0 (base frame at the shoulder)"
  joint_range: "P. Corke, Robotics, Vision and Control (RVC) toolbox mdl_puma560 qlim: [-160 160; -45 225; -225 45; -110 170; -100 100; -266 266] deg"
  dynamics: "P. Corke and B. Armstrong-Helouvry, 'A search for consensus among model parameters reported for the PUMA 560 robot', ICRA 1994; values as in Corke's mdl_puma560 (link masses, centres of mass, inertias, motor inertia Jm, gear ratio G, motor viscous B and Coulomb Tc)"
  joint_names: "j1 .. j6, the joint numbers of the DH table (Corke's mdl_puma560); the PUMA 560 has no ROS driver whose names would apply. A ROS-Industrial controller expects joint_1 .. joint_6 by default (wiki.ros.org/industrial_robot_client/joint_naming): rename the joints in a copy of this file for one"
  velocity: "not given in the sources above: left unset; give limits in the motion program"
  acceleration: "not given in the sources above: left unset"
  jerk: "not given in the sources above: left unset"
  torque: "not given in the sources above: left unset"
convention: standard_dh
gravity: [0.0, 0.0, -9.81]
joints:
  - {name: j1, a: 0.0,    alpha_deg: 90,  d: 0.0,     lower_deg: -160, upper_deg: 160,
     mass: 0.0,  com: [0.0, 0.0, 0.0],         inertia: [0.0, 0.35, 0.0, 0.0, 0.0, 0.0],
     rotor_inertia: 200.0e-6, gear_ratio: -62.6111, viscous: 1.48e-3,  coulomb: [0.395, -0.435]}
  - {name: j2, a: 0.4318, alpha_deg: 0,   d: 0.0,     lower_deg: -45,  upper_deg: 225,
     mass: 17.4, com: [-0.3638, 0.006, 0.2275], inertia: [0.13, 0.524, 0.539, 0.0, 0.0, 0.0],
     rotor_inertia: 200.0e-6, gear_ratio: 107.815,  viscous: 0.817e-3, coulomb: [0.126, -0.071]}
  - {name: j3, a: 0.0203, alpha_deg: -90, d: 0.15005, lower_deg: -225, upper_deg: 45,
     mass: 4.8,  com: [-0.0203, -0.0141, 0.070], inertia: [0.066, 0.086, 0.0125, 0.0, 0.0, 0.0],
     rotor_inertia: 200.0e-6, gear_ratio: -53.7063, viscous: 1.38e-3,  coulomb: [0.132, -0.105]}
  - {name: j4, a: 0.0,    alpha_deg: 90,  d: 0.4318,  lower_deg: -110, upper_deg: 170,
     mass: 0.82, com: [0.0, 0.019, 0.0],         inertia: [1.8e-3, 1.3e-3, 1.8e-3, 0.0, 0.0, 0.0],
     rotor_inertia: 33.0e-6,  gear_ratio: 76.0364,  viscous: 71.2e-6,  coulomb: [11.2e-3, -16.9e-3]}
  - {name: j5, a: 0.0,    alpha_deg: -90, d: 0.0,     lower_deg: -100, upper_deg: 100,
     mass: 0.34, com: [0.0, 0.0, 0.0],           inertia: [0.3e-3, 0.4e-3, 0.3e-3, 0.0, 0.0, 0.0],
     rotor_inertia: 33.0e-6,  gear_ratio: 71.923,   viscous: 82.6e-6,  coulomb: [9.26e-3, -14.5e-3]}
  - {name: j6, a: 0.0,    alpha_deg: 0,   d: 0.0,     lower_deg: -266, upper_deg: 266,
     mass: 0.09, com: [0.0, 0.0, 0.032],         inertia: [0.15e-3, 0.15e-3, 0.04e-3, 0.0, 0.0, 0.0],
     rotor_inertia: 33.0e-6,  gear_ratio: 76.686,   viscous: 36.7e-6,  coulomb: [3.96e-3, -10.5e-3]}
