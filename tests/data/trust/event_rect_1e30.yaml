# An event rectangle far beyond the map: its unclipped cell walk ran for
# minutes ([-1e4, 1e4]^2 already) (issue 18). Clipped to the map now: every
# obstacle vanishes at 1 s. (1e30 is out of the stated range: exit 1.)
name: event_rect_1e30
map: ../../../maps/case_a.yaml
robots:
  - id: 0
    start: [0.75, 7.5]
    goal: [4.7, 3.0]
events:
  - t: 1.0
    action: vanish
    rect: [-1e30, -1e30, 1e30, 1e30]
