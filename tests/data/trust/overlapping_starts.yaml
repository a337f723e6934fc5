# Two robots 0.1 m apart at the start: loaded, then failed at run time (issue 18).
name: overlapping_starts
map: ../../../maps/case_a.yaml
robots:
  - id: 0
    start: [0.75, 7.5]
    goal: [4.7, 3.0]
  - id: 1
    start: [0.85, 7.5]
    goal: [4.7, 3.5]
