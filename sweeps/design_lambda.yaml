# The paper's Fig. 6 carried from the capability indices to the vehicle: tooth sets across
# λ ∈ [1.3, 2.5] at the paper's total reduction i_w = 11.46, each the best set of
#   eaxle design search --lambda L --iw 11.46 --count 1
# (Table 3's own set, λ = 1.698, is the operating point marked on the plots), with the
# vehicle-level outcome of each: the Scenario I escape-time ratio Mode 1 / 2B (C1), and the
# Scenario II ΔT_w capacity and yaw-rate error of Mode 2A (C1) against Mode 1. The design is set
# for every node (axle.teeth: the plant, the allocator, the CAN bridge read the same axle).
# 7 tooth sets × (2 + 2) runs = 28 points.
#   eaxle sweep sweeps/design_lambda.yaml --out out/design_lambda
#   eaxle sweep plot out/design_lambda --x design.lambda --metric escape_time --ratio 1/2B
#   eaxle sweep plot out/design_lambda --x design.lambda --metric delta_tw_mean_abs --ratio 2A/1
name: design_lambda
description: "Tooth sets across lambda 1.3-2.5 at i_w = 11.46: escape-time ratio (Scenario I), delta T_w and yaw error (Scenario II)"
scenarios:
  - {name: scenario1_split_mu, modes: ["1", "2B"]}
  - {name: scenario2_80kmh_5deg, modes: ["1", "2A"]}
clutch: C1
grid:
  axle.teeth:                      # zS,zRd,zRo,zPd,zPo,zp,zf (Table 3 order)   λ       i_w
    - "51,130,117,39,27,24,83"     #                                            1.300   11.460
    - "59,152,133,48,28,29,86"     #                                            1.500   11.460
    - "19,110,85,44,20,73,85"      #                                            1.700   11.460
    - "46,141,114,47,20,31,61"     #                                            1.900   11.460
    - "29,150,105,60,20,109,115"   #                                            2.100   11.460
    - "34,150,115,60,20,85,96"     #                                            2.300   11.460
    - "23,140,105,60,18,81,61"     #                                            2.500   11.460
# The maps `eaxle analyze --sweep DIR` puts in its report, over each tooth set's lambda.
report:
  - title: "Scenario I escape-time ratio t_e(Mode 1) / t_e(Mode 2B) over λ"
    x: design.lambda
    metric: escape.escape_time
    ratio: 1/2B
    claims:
      - {threshold: ">= 1.8", says: "the paper's 0.43 / 0.19 s = 2.3×, within 20 %"}
  - title: "Scenario II yaw-rate error ratio |e_r|(Mode 1) / |e_r|(Mode 2A) over λ"
    x: design.lambda
    metric: window.yaw_rate_error_mean_abs_deg_s
    ratio: 1/2A
    claims:
      - {threshold: ">= 5", says: "Mode 2A cuts the mean yaw-rate error at least 5×"}
  - title: "Scenario II ΔT_w gain, mean ΔT_w of Mode 2A / Mode 1, over λ"
    x: design.lambda
    metric: window.delta_tw_mean
    ratio: 2A/1
    claims:
      - {threshold: "> 1.3", says: "Mode 2A realizes more than 1.3× the differential torque (paper: 1.41)"}
