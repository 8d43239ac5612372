# The neighbourhood of the shipped Scenario II point (80 km/h, δ_f = 5°): Mode 1 against Mode 2A with
# C1 over the reference's aggressiveness η ± 5 % (of the friction circle the reference respects) and
# the grade ± 10 % (α), the controller told the road's grade. 3 × 3 grid × 2 modes = 18 points of
# 28 s simulated time (≈ 20 s of one core each).
#   eaxle sweep sweeps/robustness_scenario2_local.yaml --out out/robust2_local --workers 1
#   eaxle sweep plot out/robust2_local --metric yaw_rate_error_mean_abs_deg_s --ratio 1/2A
name: robustness_scenario2_local
description: "Scenario II 80 km/h, 5 deg: Mode 1 vs 2A (C1) over eta +-5 % x grade +-10 % around the shipped point"
scenarios: scenario2_80kmh_5deg
modes: ["1", "2A"]
clutch: C1
grid:
  allocator.reference.adhesion_margin: [0.8075, 0.85, 0.8925]   # 1, η ± 5 % (0.85: shipped)
  sim.scenario.grade: {values: [0.306, 0.34, 0.374], with: [allocator.reference.road_grade]}  # rad, ± 10 % (0.34: shipped)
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
