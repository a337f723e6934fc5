# The paper's robot with a plausible inertia: a uniform disc of the body's
# radius, 0.125 m (L / 2), I = M R^2 / 2 = 1.13 x 0.125^2 / 2 = 0.00883 kg m^2,
# rounded to 0.009. Everything else as robots/paper.yaml. Its effect on the
# wheel torques: robots/README.md.
name: disc_0p125
description: the paper's robot as a uniform 0.125 m disc (I = M R^2 / 2)
wheel_radius: 0.035
axle_length: 0.25
mass: 1.130
inertia: 0.009
limits:
  speed: 0.4
  acceleration: 0.5
  angular_speed: 4.8
  angular_acceleration: 2.0
  wheel_speed: 0.6
  wheel_torque: 1.0
