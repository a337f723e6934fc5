# Dynamic scenario (issue 8): Case A, and the door the shortest path takes
# (the 0.8 m opening in the wall at y = 5.6..5.8 m, x = 1.6..2.4 m) closes
# at t = 4 s, while the robot is on its way to it. The mission notices the
# map update through the HAL, finds its path ahead blocked and replans from
# where it is, round by the wide opening at x = 4.7..6.0 m.
name: dynamic_door
description: "Case A with the door at x 1.6-2.4 m, y 5.6-5.8 m closing at t = 4 s"
map: ../case_a.yaml
clearance: 0.15
robots:
  - id: 0
    start: [0.75, 7.50]
    goal: [4.70, 3.00]
events:
  - t: 4.0
    action: appear
    rect: [1.6, 5.6, 2.4, 5.8]
