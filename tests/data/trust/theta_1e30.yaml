# A start heading of 1e30 rad: amr_wrap_pi looped forever (issue 18).
name: theta_1e30
map: ../../../maps/case_a.yaml
robots:
  - id: 0
    start: [0.75, 7.5, 1e30]
    goal: [4.7, 3.0]
