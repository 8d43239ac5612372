# Torque-vectoring controller and allocator (node `allocator`). ROS 2 parameter file; SI units.
# The axle design (Table 3 teeth, motor envelope, clutches) comes from eaxle_model's axle.yaml under
# '/**'. The vehicle block is the controller's own model of the car, not the plant: the values
# below assume the plant's src/eaxle_plant/eaxle_plant/config/sim.yaml (mass, wheelbase, weight
# split, rear track, tire radius, aero) and differ from it only where a design choice says so.
allocator:
  ros__parameters:
    vehicle:
      mass: 275.0                 # kg, with driver (sim.yaml vehicle.mass)
      wheelbase: 1.55             # m (sim.yaml vehicle.wheelbase)
      cg_to_front: 0.8215         # m, a = (1 − 0.47)·L: 47 % of the weight on the front axle (sim.yaml)
      cg_height: 0.28             # m (sim.yaml vehicle.cg_height), for the traction control's normal loads
      track_rear: 1.2             # m, t_r of eq. 55 (sim.yaml vehicle.track_rear)
      wheel_radius: 0.225         # m, R_w of eq. 55 (sim.yaml vehicle.wheel_radius)
      cornering_stiffness_front: 33000.0  # N/rad, front axle: 2 × the plant's tire K_y at its static 634 N load
      cornering_stiffness_rear: 48000.0   # N/rad, DESIRED, not the plant's 35.5 kN/rad: it sets the reference's
                                  #   understeer gradient K_us = (m/L)(b/C_f − a/C_r) = 8.9e-4 rad/(m/s²)
                                  #   = 0.5 deg/g, mildly understeering (the linear plant is ≈ neutral)
      lift_area: 3.0              # m², C_L·A for the aero load in the adhesion limit (sim.yaml vehicle.lift_area)
      air_density: 1.225          # kg/m³ (sim.yaml vehicle.air_density)
    reference:
      time_constant: 0.1          # s, first-order lag τ_r: about the car's own yaw response time
      adhesion_margin: 0.85       # 1, η: |r_ref| ≤ 0.85·a_y,max/v_x, a_y,max the whole car's friction circle
                                  #   √((μ g_n)² − a_d²). At 80, 70, 60 km/h Mode 1 sustains 0.79, 0.83, 0.84
                                  #   of it and Mode 2A 0.855 at 80 km/h, more below (README: Yaw-rate reference)
      road_mu: 1.6                # 1, the paper's high-adhesion road (Table 4)
      road_grade: 0.0             # rad, θ of the normal load m·g·cos θ: the scenario's road (its file sets it)
      drive_time: 0.5             # s, low-pass of the drive's friction use a_d = T_Σ/(R_w m)
    yaw_control:
      kp: 1000.0                  # N·m/(rad/s) of rear yaw moment: ≥ 50° phase margin with the 2A clutch's
      ki: 5000.0                  # N·m/rad      40 ms actuator, tires down to 10 % of their stiffness (README);
                                  #   kp ≥ 1500 spins the car at 60 km/h, 10° (too much inner-wheel torque)
      delta_tw_limit: 400.0       # N·m, |ΔT_w*| ≤ 400: Mode 2A's best at Scenario II's α ≈ 0.75 (≈ 360 N·m)
      delta_tw_rate: 4000.0       # N·m/s: 0.1 s from zero to the limit
      min_speed: 3.0              # m/s, no yaw control below (launch, parking)
    allocation:
      slip_speed_min: 0.5         # rad/s, a Mode 2A clutch below this |Δω_c| gets no torque (direction unknown)
    traction:                     # slip limit per driven wheel, every mode (README: Traction control)
      enabled: true
      peak_slip_per_mu: 0.0772    # 1, κ_peak/μ = Bx_peak·C_x/c_x = 1.404·1.65/30 of sim.yaml's tire (C_x = 1.65, E_x = 0, c_x = 30)
      slip_margin: 1.3            # 1, ρ: the limit 30 % beyond the estimated peak slip (the estimate then rises quickly; ≥ 0.98 of the peak force)
      mu_min: 1.0                 # 1, the slip limit never assumes less friction: κ_max ≥ 0.10, what a launch needs to build the contact deflection
      estimate_time: 0.005        # s, low-pass of μ̂
      wheel_inertia: 0.3          # kg·m², J_w (sim.yaml vehicle.wheel_inertia)
      relaxation_length: 0.12     # m, σ_κ of the slip observer (sim.yaml tire.relaxation_long)
      time_constant: 0.03         # s, τ: the slip approaches its limit no faster
      kp: 300.0                   # N·m·s/m of slip speed above s*: ≈ 130 rad/s with the wheel's ≈ 0.5 kg·m² (2B)
      ki: 10000.0                 # N·m/m: integral time 30 ms
      release_margin: 20.0        # N·m: lift the limit once it stands this far above the wheel's torque
    clutch_command:
      lag_compensation: true      # lead (1 + τ_a s)/(1 + τ_f s) against the ball-ramp lag τ_a = 30 ms (axle.yaml)
      lead_filter_time: 0.005     # s, τ_f: the lag the compensated actuator keeps
      lock_engagement_torque: 150.0  # N·m while a clutch to lock still slips: above the 2B lock's own
                                  #   T_mR/κ_o = 132 N·m, half the 300 N·m capacity (eq. 41)
      lock_sync_slip: 15.0        # rad/s |Δω_c| synchronous enough to lock at F_N,max: the supervisor's lock_slip_max
    stick_guard:
      enabled: true               # keep Mode 2A's (F_N, Δω_c) outside the predicted stick-slip region (README)
      margin: 0.3                 # 1, the clutch's Stribeck slope stays above 0.7·c_crit: 30 % of the damping in reserve
      # c_crit over vehicle speed, N·m·s/rad: eaxle_plant.stickslip.guard_calibration of the shipped plant
      # (sim.yaml, axle.yaml), conservative for linear interpolation; a test holds it to the plant
      speeds: [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.5, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0]
      critical_slope: [-1.3241, -1.3241, -1.35, -1.2519, -0.699, -0.4977, -0.4977, -0.4987, -0.6163, -0.727,
                       -0.8315, -1.0229, -1.1922, -1.3745, -1.5264, -1.7461, -1.8368, -1.7979, -1.7459, -1.7459]
    safe_torque_ramp: 210.0       # N·m/s per motor in MODE_SAFE: 21 N·m to zero in 0.1 s
    mode_timeout: 0.1             # s, 10 missed ModeStates (100 Hz) count as MODE_SAFE
    report_solve_time: false      # true publishes the allocation's wall-clock time: bags then differ run to run
