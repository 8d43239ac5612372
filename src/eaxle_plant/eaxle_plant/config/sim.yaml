# Plant node `sim` (ROS 2 parameter file). SI units; every value with its unit and source.
# The axle design (Table 3 teeth, motor envelope, clutches) comes from eaxle_model's axle.yaml under
# '/**' and is not repeated here. Scenario files override sim.scenario.* (the default here is the
# gentle straight drive, scenarios/straight_gentle.yaml).
sim:
  ros__parameters:
    rate_hz: 1000.0            # Hz, plant step and publish rate (1 kHz, the inverters' setpoint frame rate)
    substeps: 1                # 1, integration substeps per plant step; the driveline step is exact, the rest
                               #   second order: 1 and 10 substeps agree within 0.5 % on every reported metric
                               #   (tests/test_step_convergence.py)
    command_timeout: 0.05      # s, no AxleCommand for 50 ms (50 missed cycles) -> zero torque, clutches open

    driveline:
      motor_inertia: 2.74e-4   # kg·m², AMK DD5-14-10-POW rotor (AMK datasheet)
      gear_inertia: 1.6e-4     # kg·m², one side's sun, 3 compound planets, rings R_d/R_o and pinion reflected
                               #   to the motor (estimate: steel gears of module 1 mm at the Table 3 tooth
                               #   numbers; rings ≈ 1.2e-3 and 0.7e-3 kg·m² times k_d², k_o²)
      shaft_stiffness: 5000.0  # N·m/rad, k_s: steel half-shaft Ø22 mm × 0.35 m, G·J_p/L = 5.2e3, with CV joints
      shaft_damping: 15.0      # N·m·s/rad, c_s: lumped damping of shaft, CV joints and tire carcass (the transient
                               #   tire model has no carcass damping): damping ratio ≈ 0.5 of the 49 Hz shaft mode
      lock_stiffness: 2.0e+5   # N·m/rad, k_c of eq. 49: 1.5 mrad wind-up at the 300 N·m capacity
      lock_damping: 60.0       # N·m·s/rad, c_c of eq. 49: critical damping of the ≈1.1 kHz coupling mode
      inverter_time_constant: 0.005  # s, first-order lag of the realized torque: AMK setpoints arrive every 5 ms
                               #   on CAN and the current loop adds ≈ 1 ms
      regen_fraction: 0.0      # 1, traction quadrant only (paper §5: T_m ≥ 0)
      clutch_open_force: 40.0  # N, below it a clutch neither sticks nor counts as slipping (≈ 3 N·m drag)

    clutch_thermal:            # one wet multi-plate pack per clutch, lumped (eaxle_plant/thermal.py); plausible values
                               #   for a 300 N·m pack of ≈ 100 mm plates, ranges for such packs in brackets
      heat_capacity: 400.0     # J/K, C: ≈ 0.7 kg of steel plates, hub and basket share (460 J/(kg·K)) plus ≈ 0.04 kg of
                               #   oil in the pack (1.9 kJ/(kg·K)) [200-1000]
      heat_transfer: 25.0      # W/K, hA: ≈ 0.03 m² of wetted plate face at h ≈ 800 W/(m²·K) with splash and groove
                               #   flow [10-200]; τ = C/hA = 16 s; 3.2 kW of slip (2A at 80 km/h) settles 128 K over the oil
      oil_temperature: 80.0    # °C, T_oil: axle oil at operating temperature [60-110]
      initial_temperature: 80.0  # °C, the packs start at the oil temperature
    vehicle:                   # Formula SAE electric RWD car, public team/simulator data
      mass: 275.0              # kg, with driver (TUM/AMZ FSAE models: 270-280 kg)
      yaw_inertia: 120.0       # kg·m², I_z (FSAE: 100-150)
      wheelbase: 1.55          # m (FSAE: 1.53-1.60)
      front_weight_fraction: 0.47  # 1, b/L (FSAE: 46-48 % front)
      cg_height: 0.28          # m (FSAE: 0.26-0.30)
      track_front: 1.2         # m (FSAE: ≈1.2)
      track_rear: 1.2          # m (FSAE: ≈1.2)
      wheel_radius: 0.225      # m, R_w: 18" slick on a 10" rim, loaded (FSAE: 0.20-0.23)
      wheel_inertia: 0.3       # kg·m², J_w per wheel with hub and disc (FSAE: 0.25-0.4)
      drag_area: 1.3           # m², C_d·A (FSAE with aero: 1.1-1.6)
      lift_area: 3.0           # m², C_l·A downforce (FSAE: 2.7-3.6)
      aero_front_fraction: 0.45  # 1, aero balance (typical FSAE 40-50 % front)
      air_density: 1.225       # kg/m³, ISA sea level
      rolling_resistance: 0.015  # 1, f_r of racing slicks (0.01-0.02)
      rolling_speed: 0.1       # m/s, rolling resistance builds from zero over ±0.1 m/s (no stiction at rest)
      roll_stiffness_front: 0.65 # 1, front share of lateral load transfer: front-biased roll stiffness, the usual
                               #   stable FSAE setup (0.6 spins without TV under full-power limit cornering, Scenario II)
      ackermann: 0.0           # 1, parallel steer (FSAE cars often run little or anti Ackermann)

    tire:                      # Pacejka Magic Formula, FSAE 18x6-10 slick class (see tire.py for the model)
      long_stiffness: 30.0     # 1, K_x/F_z: longitudinal slip stiffness 30 N per unit slip per N
                               #   (race slicks 20-40; peak at κ ≈ 0.10-0.15 at μ = 1.6)
      cornering_coefficient: 31.25  # 1/rad, p_Ky1: K_y/F_z = 25 1/rad at F_z0 (FSAE slicks ≈ 20-30)
      cornering_load_ratio: 2.0     # 1, p_Ky2: cornering stiffness peaks at 2·F_z0
      nominal_load: 700.0      # N, F_z0 ≈ static corner load of the car
      shape_long: 1.65         # 1, C_x (Pacejka & Bakker 1992 typical longitudinal shape factor)
      shape_lat: 1.3           # 1, C_y (Pacejka & Bakker 1992 typical lateral shape factor)
      curvature_long: 0.0      # 1, E_x (no curvature shaping)
      curvature_lat: 0.0       # 1, E_y
      friction_load_sensitivity: 0.0  # 1, p_D of μ(F_z) = μ (1 + p_D (F_z − F_z0)/F_z0); slicks measure −0.1 … −0.3
                               #   (see the package README: off, the scenarios' μ are the friction at the wheel)
      relaxation_long: 0.12    # m, σ_κ (Pacejka 2012 §7.2: of the order of the tire radius or less)
      relaxation_lat: 0.2      # m, σ_α
      low_speed_damping: 2000.0  # N·s/m, k_Vlow0: damps the wheel-on-tire modes at rest (ζ ≈ 0.9 one wheel, 0.4 locked axle)
      low_speed: 3.0           # m/s, V_low: the damping fades out by a half cosine up to here (Pacejka 2012 §7.2)
      slip_limit: 1.0          # 1, |κ'|, |tan α'| ≤ 1: beyond, the contact patch slides

    driver:                    # PI speed control, the same for every mode (paper §5.2)
      speed_kp: 1000.0         # N·m/(m/s): crossover kp/(m·R_w) ≈ 16 rad/s (2.6 Hz), above the 1.75 Hz at which
                               #   T_Σ moves Mode 2A's ΔT_w limit (slope G_tv) through cornering drag (README)
      speed_ki: 1000.0         # N·m/m: integral time kp/ki = 1 s
      torque_max: 700.0        # N·m, full pedal: above every mode's feasible T_Σ (2T_0 = 481, (1+λ)T_0 = 649)

    scenario:                  # default: the gentle straight drive (eaxle_bringup/scenarios/straight_gentle.yaml)
      name: straight_gentle
      description: "Gentle straight drive from 10 m/s, T_sum request at most 100 N.m, dry asphalt (mu 1.2); an automatic supervisor stays in Mode 1"
      duration: 10.0
      stop_speed: 0.0
      initial_speed: 10.0
      grade: 0.0
      mu: [1.2, 1.2, 1.2, 1.2]
      patch_start: [0.0]
      patch_end: [0.0]
      patch_mu_left: [1.2]
      patch_mu_right: [1.2]
      steer_kind: none
      steer_amplitude: 0.0
      steer_start: 0.0
      steer_ramp_time: 1.0
      steer_frequency: 0.0
      steer_ratio: 1.0
      driver: torque_profile
      target_speed: 0.0
      torque_times: [0.0, 2.0, 8.0, 10.0]
      torque_values: [40.0, 100.0, 100.0, 40.0]
      park_request: false
      escape_speed: 0.0
      eval_start: 2.0
      eval_end: 10.0
      time_offset: 0.0
