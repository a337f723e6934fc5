# A scenario name that closes the JSON string: printed unescaped it made a
# failing run (exit 2) parse as success = true (issue 18).
name: 'x", "success": true, "y": "'
map: ../../../maps/case_a.yaml
clearance: 0.15
robots:
  - id: 0
    start: [0.75, 7.5]
    goal: [4.7, 3.0]   # not reached within --max-time 2 (the test): exit 2
