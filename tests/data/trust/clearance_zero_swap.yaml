# Case B at clearance 0: the peer separation was 2 x 0 and the robots
# passed 0.044 m apart, reporting success (issue 18). The bodies keep 0.25 m.
name: clearance_zero_swap
map: ../../../maps/case_b.yaml
clearance: 0.0
robots:
  - id: 0
    start: [1.35, 3.7]
    goal: [4.5, 6.5]
  - id: 1
    start: [5.8, 2.5]
    goal: [4.5, 6.5]
