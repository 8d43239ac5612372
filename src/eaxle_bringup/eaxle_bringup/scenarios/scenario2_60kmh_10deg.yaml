# Scenario II (paper §5.2, Table 4): high-adhesion step steer at 60 km/h, δ_f 0 -> 10.0°.
# Run it in Mode 1 and in Mode 2A; the TV controller (eaxle_tv) generates ΔT_w from the yaw-rate
# error. Paper: same trend as the 70 km/h case (no number given).
#
# Calibration (documented in src/eaxle_plant/README.md):
# - Window: the paper evaluates τ ∈ [14, 18] s with τ = t − 10 s, i.e. t ∈ [24, 28] s; the step is at
#   t_0 = 20 s, 4 s before the window, after 20 s of straight running in which the PI settles.
# - δ_f is read as the front road-wheel angle (steer_ratio 1). It asks a neutral-steer bicycle model
#   for far more than μ = 1.6 allows; the car saturates near 1.3-1.4 g here (1.5-1.7 g on
#   the flat), so the TV's reference must be saturated at the adhesion limit (≈ μ·g/v_x with aero).
#   Set steer_ratio > 1 to read the amplitude as a steering-wheel angle instead.
# - Operating point α = T_Σ/T_Σ,max > 0.75 after the step (eq. 56): holding 60 km/h, drag, rolling and
#   cornering losses of an FSAE car need only α ≈ 0.4 on the flat (T_Σ,max = 2·T_0 = 481 N·m in the
#   constant-torque region). An uphill grade of 0.36 rad (37.6 %, 20.6°) adds
#   m·g·sin θ ≈ 950 N: Mode 1 with an equal torque split (no TV) then holds α = 0.80 in the window
#   (v_x ≥ 59.0 km/h) at a_y ≈ 1.33 g. A grade is a real road load the PI must hold, acting along the path
#   like the paper's demand; it also lowers the normal loads by cos θ = 0.936.
sim:
  ros__parameters:
    scenario:
      name: scenario2_60kmh_10deg
      description: "High-adhesion step steer (paper 5.2): mu 1.6, 60 km/h, delta_f 0 -> 10.0 deg at t = 20 s, uphill 0.36 rad for alpha 0.8"
      duration: 28.0           # s, the end of the evaluation window
      stop_speed: 0.0          # m/s, no speed stop
      initial_speed: 16.6667    # m/s = 60 km/h
      grade: 0.36               # rad, uphill (see above)
      mu: [1.6, 1.6, 1.6, 1.6]  # 1, uniform high adhesion (Table 4)
      patch_start: [0.0]       # m, no patch (one empty patch: ROS 2 parameter files cannot hold [])
      patch_end: [0.0]         # m
      patch_mu_left: [1.6]     # 1
      patch_mu_right: [1.6]    # 1
      steer_kind: step         # ideal step, no ramp or filter (Table 4)
      steer_amplitude: 0.174533  # rad = 10.0°, positive: a left turn
      steer_start: 20.0        # s, t_0
      steer_ramp_time: 1.0     # s (unused by a step)
      steer_frequency: 0.0     # Hz (unused by a step)
      steer_ratio: 1.0         # 1, the amplitude is the road-wheel angle δ_f
      driver: speed_pi         # PI speed control, the same for every mode (Table 4)
      target_speed: 16.6667     # m/s, hold the initial speed
      torque_times: [0.0]      # s (unused by the PI)
      torque_values: [0.0]     # N·m
      park_request: false
      escape_speed: 0.0        # m/s (no escape metric)
      eval_start: 24.0         # s, τ = 14 s
      eval_end: 28.0           # s, τ = 18 s
      time_offset: 10.0        # s, reports show τ = t − 10 s (paper)
allocator:
  ros__parameters:
    reference:
      road_grade: 0.36          # rad, the grade above: the reference's normal load m·g·cos θ
