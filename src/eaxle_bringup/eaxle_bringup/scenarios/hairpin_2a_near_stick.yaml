# Mode 2A near stick: a tight, steep uphill hairpin at 3.5 m/s (12.6 km/h) with a slippery front axle,
# the case the stick-slip guard exists for (src/eaxle_tv/README.md, "Stick-slip guard"). Run it forced:
#   eaxle run hairpin_2a_near_stick --mode 2A --clutch C1                                  # guarded
#   eaxle run hairpin_2a_near_stick --mode 2A --clutch C1 --set allocator.stick_guard.enabled=false
#
# Why it reaches the stick-slip region: 2A moves torque only where Mode 1 cannot reach ΔT_w* (eq. 30),
# i.e. with a motor at its limit, T_Σ > T_0 = 240.6 N·m. At a crawl that takes a steep grade (0.52 rad:
# T_Σ ≈ 290 N·m holds 3.5 m/s). The front tires on μ = 0.7 make the car understeer, so the yaw PI
# asks ≈ −300 N·m of ΔT_w, beyond Mode 1's 2·T_0 − T_Σ. The hairpin (δ_f = 0.6 rad, R ≈ 2.7 m)
# drives the outer (right) wheel so much faster than the inner one that C1's slip falls to
# ≈ 1–5 rad/s (eq. 47: zero at ω_R/ω_L = λ), inside the unstable band of the Stribeck law
# (below ≈ 7 rad/s, eaxle modal --stickslip). Unguarded, C1 falls into stick-slip from ≈ 5.5 s on
# (the clutch sticks and breaks loose about ten times a second); guarded, the allocator gives the
# clutch no torque there and 2A behaves as Mode 1. The automatic supervisor would not enter 2A
# here at all (|v_x| < tv.speed_min, |Δω_c| < tv.slip_enter).
sim:
  ros__parameters:
    scenario:
      name: hairpin_2a_near_stick
      description: "Steep tight uphill hairpin at 3.5 m/s, front mu 0.7: a forced Mode 2A slips near stick (stick-slip guard case)"
      duration: 9.0            # s
      stop_speed: 0.0          # m/s, no speed stop
      initial_speed: 3.5       # m/s
      grade: 0.52              # rad, uphill: T_Σ above T_0 at a crawl
      mu: [0.7, 0.7, 1.6, 1.6]  # 1, fl fr rl rr: a slippery front axle (understeer), dry rear
      patch_start: [0.0]       # m, no patch (one empty patch: ROS 2 parameter files cannot hold [])
      patch_end: [0.0]         # m
      patch_mu_left: [1.6]     # 1
      patch_mu_right: [1.6]    # 1
      steer_kind: ramp         # into the hairpin over 3 s
      steer_amplitude: 0.6     # rad, positive: a left turn (C1 helps)
      steer_start: 1.0         # s
      steer_ramp_time: 3.0     # s
      steer_frequency: 0.0     # Hz (unused by a ramp)
      steer_ratio: 1.0         # 1, the amplitude is the road-wheel angle δ_f
      driver: speed_pi         # PI holds target_speed
      target_speed: 3.5        # m/s
      torque_times: [0.0]      # s (unused by the PI)
      torque_values: [0.0]     # N·m
      park_request: false
      escape_speed: 0.0        # m/s (no escape metric)
      eval_start: 5.0          # s, in the hairpin
      eval_end: 9.0            # s
      time_offset: 0.0         # s
allocator:
  ros__parameters:
    reference:
      road_grade: 0.52          # rad, the grade above: the reference's normal load m·g·cos θ
