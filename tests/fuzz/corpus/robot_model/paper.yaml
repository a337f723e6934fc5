# The paper's robot (Table/text after Eqs. 23-30: r = 0.035 m, L = 0.25 m,
# M = 1.130 kg, I = 0.36 kg m^2, Ts = 0.2 s) with our motion limits, where
# the paper gives none. amr_sim's built-in model, bit for bit
# (amr_robot_model_paper; tools/tests/test_robot_model.py checks it), and the
# model linked into the target images (tools/amrtools/robot2c.py).
# Every field, its unit and range: robots/README.md.
name: paper
description: >-
  Differential-drive robot of the paper; I = 0.36 kg m^2 is the paper's
  number, a radius of gyration of 0.56 m (robots/README.md, "The inertia").
wheel_radius: 0.035   # m (paper)
axle_length: 0.25     # m between the driving wheels (paper's L)
mass: 1.130           # kg (paper)
inertia: 0.36         # kg m^2 about the centre, vertical axis (paper; see README)
limits:               # ours: the paper gives no limits
  speed: 0.4                 # m/s, platform
  acceleration: 0.5          # m/s^2, platform
  angular_speed: 4.8         # rad/s: 2 wheel_speed / axle_length, what the wheels allow
  angular_acceleration: 2.0  # rad/s^2 (turning in place)
  wheel_speed: 0.6           # m/s at each wheel's rim (17.1 rad/s at r = 0.035 m)
  wheel_torque: 1.0          # N m, each wheel (Case A peaks at 0.263 N m)
  # jerk: m/s^3, optional; left out: no jerk limit (the reference has none)
