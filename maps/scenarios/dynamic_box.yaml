# Dynamic scenario (issue 8): Case A; a box (0.3 x 0.4 m) is put down on
# the long leg of the path at t = 8 s and taken away at t = 20 s. The
# mission replans from where it is, passing above the box (the corridor
# keeps 0.6 m free between the box and the wall at y = 5.6 m).
name: dynamic_box
description: "Case A with a box appearing on the path at t = 8 s (x 3.5-3.8 m, y 4.6-5.0 m), gone at t = 20 s"
map: ../case_a.yaml
clearance: 0.15
robots:
  - id: 0
    start: [0.75, 7.50]
    goal: [4.70, 3.00]
events:
  - t: 8.0
    action: appear
    rect: [3.5, 4.6, 3.8, 5.0]
  - t: 20.0
    action: vanish
    rect: [3.5, 4.6, 3.8, 5.0]
