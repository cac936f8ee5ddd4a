# A study (armtraj sweep, docs/studies.md): the paper's program (Table 1) over a grid of speed
# overrides and payloads, tracked on the MuJoCo plant by two controllers. 8 x 6 x 2 = 96 cases,
# about a minute on 2 cores:   armtraj sweep examples/paper_study.yaml -o out/paper_study
name: paper_study
description: The paper's line under speed overrides and payloads, PID against computed torque.
programs: [paper_table1.yaml]
seed: 2022
simulate:
  rate: 1000                # servo rate, Hz
  bandwidth_hz: 25          # the README's tracking table (the PID at the same crossover)
vary:
  # the move's own tool speed limit, m/s (the program's V_max is 0.25)
  moves[0].speed: [0.08, 0.1, 0.125, 0.15, 0.175, 0.2, 0.225, 0.25]
  # a payload the program declares, kg (at the flange; the controllers' model includes it)
  payload.mass: [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
  simulate.controller: [pid, computed_torque]
