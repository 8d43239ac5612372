# The smallest useful sweep, the one CI runs: Scenario I (split-μ escape, paper §5.1) in Mode 1 and
# in Mode 2B with C1 locked, at two vehicle masses around the FSAE car's 275 kg; 0.5 s of simulated
# time each (Mode 1 escapes at t_e ≈ 0.41 s, Mode 2B at ≈ 0.18 s). 4 points.
#   eaxle sweep sweeps/smoke.yaml --out out/sweep_smoke --workers 2
name: smoke
description: "Scenario I, Mode 1 vs 2B (C1), vehicle mass 260 and 290 kg, 0.5 s each"
scenarios: scenario1_split_mu
modes: ["1", "2B"]
clutch: C1
duration: 0.5
grid:
  sim.vehicle.mass: [260.0, 290.0]
# The maps `eaxle analyze --sweep DIR` puts in its report, with the claims judged on every point.
report:
  - title: "Scenario I escape-time ratio t_e(Mode 1) / t_e(Mode 2B) over the vehicle mass"
    x: sim.vehicle.mass
    metric: escape.escape_time
    ratio: 1/2B
    claims:
      - {threshold: ">= 1", says: "Mode 2B escapes no later than Mode 1"}
      - {threshold: ">= 1.8", says: "the paper's 0.43 / 0.19 s = 2.3×, within 20 %"}
