# Robustness of the high-adhesion step steer (Scenario II, paper §5.2) around the paper's 80 km/h,
# δ_f = 5° operating point: Mode 1 against Mode 2A with C1 over the yaw reference's aggressiveness
# (the adhesion margin η of r_ref ≤ η·a_y,max/v_x, a_y,max the friction circle) and the grade that sets α = T_Σ/T_Σ,max, with a
# Latin-hypercube sample over speed, steer angle, motor power limit and the TV controller's gain at
# each grid point. 4 × 4 grid × 3 samples × 2 modes = 96 points of 28 s simulated time
# (≈ 10–15 s of one core each: a job for a cluster, or an hour on two cores).
#   eaxle sweep sweeps/robustness_scenario2.yaml --out out/robust2 --scheduler tcp://HOST:8786
#   eaxle sweep plot out/robust2 --metric yaw_rate_error_mean_abs_deg_s --ratio 1/2A
name: robustness_scenario2
description: "Scenario II: Mode 1 vs 2A (C1) over reference aggressiveness x grade, LHS over speed, steer, power, kp"
scenarios: scenario2_80kmh_5deg
modes: ["1", "2A"]
clutch: C1
grid:
  allocator.reference.adhesion_margin: [0.77, 0.81, 0.85, 0.89]   # 1, η (0.85: the shipped tuning)
  sim.scenario.grade: {values: [0.26, 0.30, 0.34, 0.38], with: [allocator.reference.road_grade]}  # rad uphill (0.34: α ≈ 0.85 in Mode 1); the reference knows the road
sample:
  method: lhs
  count: 3
  seed: 12
  ranges:
    sim.scenario.initial_speed: {range: [20.8333, 23.6111], with: [sim.scenario.target_speed]}  # m/s, 75–85 km/h
    sim.scenario.steer_amplitude: [0.0785, 0.0960]    # rad, δ_f 4.5–5.5°
    axle.motor.p_max: [31500.0, 38500.0]              # W, ±10 % of the motors' 35 kW peak (every node)
    allocator.yaw_control.kp: [800.0, 1200.0]         # N·m/(rad/s), ±20 % of the shipped 1000
# The maps `eaxle analyze --sweep DIR` puts in its report, with the paper's two Scenario II claims
# judged on every pair of points (Mode 1 and Mode 2A at the same parameters).
report:
  - title: "Scenario II yaw-rate error ratio |e_r|(Mode 1) / |e_r|(Mode 2A) over η × grade"
    x: allocator.reference.adhesion_margin
    y: sim.scenario.grade
    metric: window.yaw_rate_error_mean_abs_deg_s
    ratio: 1/2A
    claims:
      - {threshold: ">= 5", says: "Mode 2A cuts the mean yaw-rate error at least 5× (paper: 2.93 → 0.08 deg/s)"}
  - title: "Scenario II ΔT_w gain, mean ΔT_w of Mode 2A / Mode 1, over η × grade"
    x: allocator.reference.adhesion_margin
    y: sim.scenario.grade
    metric: window.delta_tw_mean
    ratio: 2A/1
    claims:
      - {threshold: "> 1.3", says: "Mode 2A realizes more than 1.3× the differential torque (paper: 1.41)"}
