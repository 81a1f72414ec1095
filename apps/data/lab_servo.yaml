# The servo parameters of the lab's robot process (parallax_robot --params), the values its
# scene uses without the file: the parallax setting of apps/thesis (PI at λ = 3 1/s,
# μ_I = 2 1/s², the 0.25 s watchdog, at least 3 points) and the arm model's twist limits
# (0.25 m/s, 1 rad/s, accelerations unlimited: the joint limits brake), and its filter's
# noise (apps/thesis PredictorTuning: 5 px, 100 px², 15 frames, 50 px/s², 2 rad/s²).
# parallax_robot has its own rig and goal (the simulated scene's), so this file has no rig
# or goal section.
parallax_servo_params: 1
control:
  rate_hz: 1000
  stale_timeout_s: 0.25
  min_points: 3
law:
  kind: proportional_integral
  gain: 3.0
  integral_gain: 2.0
filter:
  kind: ekf_coordinated_turn
  measurement_sigma_px: 5
  initial_variance_px2: 100
  max_missing_frames: 15
  linear_acceleration_px: 50
  angular_acceleration: 2
limits:
  max_linear_speed: 0.25
  max_angular_speed: 1.0
  max_linear_acceleration: .inf
  max_angular_acceleration: .inf
topics:
  twist: /parallax/twist
  status: /parallax/status
  features: /parallax/features
  joint_states: /joint_states
frames:
  twist: parallax_sensor
