# The default robot: a differential-drive base the size of a Pioneer 3-DX (chassis 0.46 m x
# 0.24 m, 0.34 m over the wheels, 0.2 m wheels on a 0.3 m track; 8 kg chassis, 9.1 kg simulated
# with wheels and casters) with motors fast enough for the paper's Section IV: 35 rad/s at the
# wheel (3.5 m/s at the rim, a real Pioneer does 1.2 m/s), which turning in place on the 0.3 m
# track is 23 rad/s of yaw. The batteries hang low between the wheels, so the centre of mass
# sits on the axle line, 3 cm below the axle (7 cm above the floor): the robot slides before it
# rolls over (half-track / COM height = 0.15 / 0.07 = 2.1, well above the friction 0.9) and
# turning in place does not push it along. Front and rear ball casters as on a
# Kobuki/TurtleBot 2 base stop the chassis pitching (the rear one touches, the front one is
# 3 mm clear). models/README.md has the derivation.
#
# Frames: the chassis frame has its origin at the axle midpoint at wheel-centre height, x
# forward, y left, z up. Units SI. Every key is required; see models/README.md.
name: diffbot
resembles: "Pioneer 3-DX sized body with faster motors (3.5 m/s, 23 rad/s in place)"
chassis:
  mesh: diffbot_chassis.obj      # drawn, and its convex hull is the collision shape
  mass: 8.0                      # kg
  com: [0.0, 0.0, -0.03]         # m, centre of mass in the chassis frame: on the axle line,
                                 # 3 cm below the axle (batteries slung between the wheels)
  inertia: [0.04, 0.08, 0.08]    # kg m² about the COM (x, y, z): radius of gyration 0.1 m,
                                 # the mass concentrated low and central
wheels:
  mesh: diffbot_wheel.obj        # drawn; the physics rolls on an exact sphere of `radius`
  radius: 0.1                    # m
  mass: 0.5                      # kg each
  track: 0.3                     # m between the two wheel contact points
  friction: 0.9                  # Coulomb coefficient, rubber tyre on a dry hard floor
                                 # (Bullet multiplies it by the ground's, 1.0 by default)
  max_torque: 8.0                # N m per wheel motor
  max_speed: 35.0                # rad/s per wheel
casters:                         # passive ball casters, frictionless
  - {x: -0.22, y: 0.0, radius: 0.03, clearance: 0.0}     # m; clearance: gap above the floor
  - {x: 0.13, y: 0.0, radius: 0.03, clearance: 0.003}
tracker:
  heading_gain: 20.0             # 1/s, pulls the body heading onto the lag model's
  speed_gain: 3.0                # 1/s, pulls the body speed onto the lag model's
                                 # (chosen by tools/random_starts.py: tools/BENCHMARKS.md)
