# Tennis (unn_rl.envs.tasks.tennis.Tennis): every key but `name` is one of its arguments.
name: tennis
time_limit: 500               # policy steps (10 s at 50 Hz)
# Eq. 7 (1 per bounce) plus shaping: the sparse bounce alone taught neither the UNN nor PPO
# anything in 1M frames here; the metric of the tables is the bounce count either way.
reward_weights: {bounce: 1.0, paddle_hit: 0.5, track: 0.02}
wall_distance: 1.0            # m
gravity: -9.81                # m/s^2
ball_radius: 0.04
# The serve comes from near the wall towards the paddle; serves towards the wall
# (serve_to_wall > 0) fall to the floor before most policies can reach them.
serve_box: [[0.75, 0.9], [-0.1, 0.1], [1.0, 1.2]]
serve_to_wall: 0.0            # probability of serving towards the wall rather than the paddle
serve_speed: [2.5, 3.5]       # m/s
serve_elevation: [0.0, 20.0]  # degrees
serve_azimuth: [-5.0, 5.0]    # degrees
min_height: 0.3               # m: below it the episode ends
court_halfwidth: 1.5          # m
track_scale: 0.3              # m
hcl_home: [0.35, 0.0, 0.9]    # m, where the HCL paddle starts
paddle_size: [0.012, 0.15, 0.15]  # m, half thickness, width, height
