# A robot built to roll over (tests only): the centre of mass 35 cm above the floor on a 0.3 m
# track, wheel friction 1.5. Half-track / COM height = 0.43, far below the friction.
name: tippy
resembles: "diffbot with a tall load"
chassis:
  mesh: ../../../models/diffbot_chassis.obj      # drawn, and its convex hull is the collision shape
  mass: 8.0                      # kg
  com: [0.0, 0.0, 0.25]          # m: a load 25 cm above the axle
  inertia: [0.04, 0.08, 0.08]    # kg m²
wheels:
  mesh: ../../../models/diffbot_wheel.obj        # drawn; the physics rolls on an exact sphere of `radius`
  radius: 0.1                    # m
  mass: 0.5                      # kg each
  track: 0.3                     # m between the two wheel contact points
  friction: 1.5                  # Coulomb coefficient, rubber tyre on a dry hard floor
                                 # (Bullet multiplies it by the ground's, 1.0 by default)
  max_torque: 8.0                # N m per wheel motor
  max_speed: 35.0                # rad/s per wheel
casters:                         # passive ball casters, frictionless
  - {x: -0.22, y: 0.0, radius: 0.03, clearance: 0.0}     # m; clearance: gap above the floor
  - {x: 0.13, y: 0.0, radius: 0.03, clearance: 0.003}
tracker:
  heading_gain: 40.0             # 1/s, pulls the body heading onto the lag model's
  speed_gain: 0.0                # 1/s, pulls the body speed onto the lag model's
