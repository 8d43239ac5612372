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
