# Scenario I (paper §5.1; calibration in src/eaxle_plant/README.md): low-speed severe split-μ escape from rest, full torque request.
# Run it in Mode 1 and in Mode 2B with C1 locked (C1 couples d_L with o_R: it aggregates torque onto
# the left, high-μ wheel, A_uni = 1 + λ = 2.70). Paper: peak high-μ wheel torque 241.72 -> 695.57 N·m
# (1.004 -> 2.890 T_0), escape time 0.43 -> 0.19 s.
#
# Calibration (documented in src/eaxle_plant/README.md):
# - μ_high = 3.2: 2B asks the left tire for (1+λ)·T_0 − λ·T_wR ≈ 2.6·T_0 ≈ 620 N·m, i.e.
#   F_x ≈ 2.8 kN at R_w = 0.225 m, while an FSAE rear wheel carries only F_z ≈ 0.72 kN static,
#   ≈ 0.95 kN under the launch load transfer. μ_high·F_z must exceed that with the launch overshoot:
#   μ = 3.0 lets the locked pair spin up (open-loop peak 2.8-3.0·T_0, te ratio 1.8-2.1), μ = 3.2 holds it
#   (open loop: peak 2.9-3.1·T_0, te ratio 2.15-2.34 over four launch variants: clutch engaging at t = 0 or
#   pre-engaged, torque step or 50 ms ramp; closed loop with the workspace's supervisor and allocator:
#   peak 3.09·T_0, te 0.175 vs 0.413 s), μ = 3.5 pushes the peak to 3.1-3.3·T_0. Read it as a prepared
#   launch surface with a sticky compound at light load (FSAE slicks reach μ_x ≈ 2.5-3 at light load on
#   the TTC belt). With μ_high = 1.6 the tire saturates: 2B peaks at 1.8-2.0·T_0 and, its locked pair
#   spinning on the falling Magic Formula, escapes *slower* than Mode 1 (te 0.60-0.61 s against 0.41-0.44 s).
# - μ_low = 0.1: ice-like, the right wheel gives ≈ 70 N, "effectively unable to provide traction".
# - v_e = 1.5 m/s: the open-loop escape times are 0.41-0.44 s (Mode 1) and 0.18-0.20 s (2B), the
#   paper's 0.43 and 0.19 s.
# - Full pedal: T_Σ request 700 N·m, above every mode's feasible T_Σ (Mode 1 2·T_0 = 481 N·m,
#   2B (1+λ)·T_0 = 649 N·m), so every mode commands both motors at T_m,max = 21 N·m.
# - Engage C1 before the motor torque rises (ball ramp: T_d = 10 ms dead time, τ_a = 30 ms): a clutch
#   engaging onto a spun-up low-μ wheel slips at up to 300 N·m, which the static mapping shows as
#   T_0 + k_1·300 N·m = 4.9·T_0 on the left wheel.
sim:
  ros__parameters:
    scenario:
      name: scenario1_split_mu
      description: "Split-mu escape from rest (paper 5.1): rear-left mu 3.2, rear-right mu 0.1, full torque request"
      duration: 2.0            # s
      stop_speed: 3.0          # m/s, twice v_e: both modes cross v_e well before the stop
      initial_speed: 0.0       # m/s, from rest
      grade: 0.0               # rad
      mu: [3.2, 0.1, 3.2, 0.1]  # 1, fl, fr, rl, rr: left track high μ, right track low μ
      patch_start: [0.0]       # m, no patch (one empty patch: ROS 2 parameter files cannot hold [])
      patch_end: [0.0]         # m
      patch_mu_left: [3.2]     # 1
      patch_mu_right: [0.1]    # 1
      steer_kind: none
      steer_amplitude: 0.0     # rad
      steer_start: 0.0         # s
      steer_ramp_time: 1.0     # s
      steer_frequency: 0.0     # Hz
      steer_ratio: 1.0         # 1
      driver: torque_profile
      target_speed: 0.0        # m/s (unused by the torque profile)
      torque_times: [0.0]      # s
      torque_values: [700.0]   # N·m, full pedal from t = 0
      park_request: false
      escape_speed: 1.5        # m/s, v_e of the escape time t_e (see above)
      eval_start: 0.0          # s, peak torque and t_e over the whole run
      eval_end: 2.0            # s
      time_offset: 0.0         # s
