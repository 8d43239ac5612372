# Supervisor (Mode 1/2A/2B/3 state machine) defaults. ROS 2 parameter file; SI units.
# The axle design (λ, envelope, clutches) comes from eaxle_model's axle.yaml under '/**'.
# Reasons for each value: src/eaxle_supervisor/README.md.
supervisor:
  ros__parameters:
    rate_hz: 100.0              # Hz, step and ModeState rate
    diagnostics_period: 1.0     # s, own /diagnostics status (also sent at every mode or fault change)
    forced_mode: auto           # auto | SAFE | 1 | 2A | 2B | 3 (the paper's fixed-mode comparisons)
    forced_clutch: C1           # C1 | C2, the clutch of a forced 2A or 2B
    sequencing:
      dwell_min: 0.3            # s in 2A/2B before a performance exit (kills mode chatter)
      release_time: 0.1         # s both clutches open before any engages: T_d + 3·τ_a = 0.01 + 0.09 s (axle.yaml)
      lock_slip_max: 15.0       # rad/s |Δω_c| below which a clutch may lock at any speed ...
      lock_speed_max: 2.0       # m/s ... or any slip below this speed (launch)
      standstill_speed: 0.05    # m/s, Mode 3 engages below this
      standstill_exit_speed: 0.3  # m/s, Mode 3 is left above this (the dual-lock bound)
    split_mu:
      slip_spin: 0.2            # 1, a rear wheel spins above this slip ratio ...
      slip_difference: 0.15     # 1, ... and this much above the other rear wheel
      min_request: 50.0         # N·m of T_Σ*, the driver must ask for traction
      detect_time: 0.01         # s, one supervisor step: with the traction control holding the spinning wheel at its
                                #   slip limit, auto engages within 10 % of forced 2B's escape (0.03 s: +13 %)
      speed_max: 8.0            # m/s (29 km/h), the 2B limit on |v_x| (either direction): an escape aid, not a driving mode
      speed_hysteresis: 1.0     # m/s, 2B engages only below 7 m/s (|v_x|)
      end_mu: 0.6               # 1, the overdriven wheel found grip when it uses more than this
      end_time: 0.1             # s
      envelope_enter: 0.98      # 1, lock-forced motor still in the constant-torque region (A_uni holds, §3.4)
      envelope_exit: 0.9        # 1, leave when the lock-forced motor's T_lim drops below 90 % of T_max
    tv:
      margin_on: 1.0            # N·m beyond the Mode 1 boundary (eq. 23); ≈ 1.4 % of it at 60 km/h
      margin_off: 20.0          # N·m inside it to leave 2A
      detect_time: 0.1          # s
      speed_min: 5.0            # m/s of |v_x|; the axle's clutch slip there is ≈ 28 rad/s
      speed_hysteresis: 1.0     # m/s
      slip_enter: 10.0          # rad/s, > 3× the Stribeck speed (3 rad/s, axle.yaml): far from stick
      slip_exit: 8.5            # rad/s, above every slip the stick-slip analysis finds unstable at any F_N ≤ F_N,max
                                #   (7.4 rad/s with the allocator's 30 % margin, eaxle modal --stickslip; a test holds it)
    thermal:                    # the packs' temperatures come from AxleState (the plant's lumped model, sim.clutch_thermal)
      temperature_limit: 180.0  # °C, wet pack with paper-based friction plates: bulk temperature limit ≈ 180-200 °C
                                #   (glazing of the friction material, ATF oxidation above ≈ 150-180 °C)
      leave_margin: 10.0        # K: 2A is left (and refused) from 170 °C; the release (T_d + 3 τ_a ≈ 0.1 s) adds
                                #   < 1 K at the 3.2 kW of Scenario II (8 K/s on a 400 J/K pack), so the pack stays below 180
      resume_margin: 40.0       # K: 2A again once the pack is below 140 °C
    faults:
      input_timeout: 0.05       # s; inputs arrive at 1 kHz (plant) and 1 kHz (allocator)
      startup_grace: 1.0        # s for the first message of every input
      clear_time: 0.5           # s without a fault before recovery
      neutral_torque: 5.0       # N·m, driver off the pedal
      speed_max: 60.0           # m/s, |v_x| beyond this is implausible (FSAE cars top out near 35 m/s)
      motor_speed_factor: 1.5   # 1 × the envelope's speed_max
      torque_request_max: 2000.0  # N·m (the axle's best is (1 + λ)·T_0 = 649 N·m)
      delta_tw_max: 2000.0      # N·m
      timeout_keywords: [timeout, stale]
      motor_keywords: [inverter, motor]
      actuator_keywords: [clutch, actuator]
      can_keywords: [eaxle_can, bus]
