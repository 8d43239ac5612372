# Robustness of the split-μ escape (Scenario I, paper §5.1) around the paper's operating point:
# Mode 1 against Mode 2B with C1 locked over the high-μ side's adhesion, the vehicle mass and the
# escape threshold v_e. The scenario's own values (μ_high 3.2, 275 kg, v_e 1.5 m/s) are the marked
# operating point. 5 × 5 × 3 grid × 2 modes = 150 points of ≤ 2 s simulated time (each ends at
# 3 m/s), ≈ 1.5 s of one core each.
#   eaxle sweep sweeps/robustness_scenario1.yaml --out out/robust1
#   eaxle sweep plot out/robust1 --x sim.scenario.mu[0,2] --y sim.vehicle.mass --metric escape_time --ratio 1/2B
name: robustness_scenario1
description: "Scenario I: Mode 1 vs 2B (C1) over mu_high x vehicle mass x escape threshold v_e"
scenarios: scenario1_split_mu
modes: ["1", "2B"]
clutch: C1
grid:
  sim.scenario.mu[0,2]: {linspace: [2.0, 3.6, 5]}   # μ of the left (high-μ) front and rear tires
  sim.vehicle.mass: {linspace: [225.0, 325.0, 5]}   # kg, with driver (the controller keeps its 275 kg model)
  sim.scenario.escape_speed: [1.0, 1.5, 2.0]        # m/s, v_e of the escape time (stop at 3 m/s)
# The map `eaxle analyze --sweep DIR` puts in its report (each cell the mean over v_e), with the
# claims judged on every one of the 75 pairs of points.
report:
  - title: "Scenario I escape-time ratio t_e(Mode 1) / t_e(Mode 2B) over μ_high × vehicle mass"
    x: sim.scenario.mu[0,2]
    y: sim.vehicle.mass
    metric: escape.escape_time
    ratio: 1/2B
    claims:
      - {threshold: ">= 1", says: "Mode 2B escapes no later than Mode 1"}
      - {threshold: ">= 1.8", says: "the paper's 0.43 / 0.19 s = 2.3×, within 20 %"}
