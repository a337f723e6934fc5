# resolution 1e28: signed overflow in collide.c under UBSan (issue 18).
image: ../../../maps/case_a.pgm
resolution: 1e28
origin: [0.0, 0.0, 0.0]
occupied_thresh: 0.65
free_thresh: 0.196
negate: 0
