# Integrated-velocity leg servos (robot actuation.type intvelocity): a position target moved at the
# commanded joint velocity, held with force kp * (target - position) - kv * velocity; kp, kv not
# tuned (results/biped/README.md, "Integrated-velocity leg servos"). Merged over a leg's own
# actuation, e.g. `- /actuation@robot.actuation: leg_servo` in an experiment's defaults.
type: intvelocity
kp: 200                       # N m/rad
kv: 10                        # N m s/rad
