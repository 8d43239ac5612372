# Realized state of the dual-motor compound-planetary axle (topic /eaxle/axle_state).
# Speeds follow the paper's Table 1: positive counter-clockwise seen from the vehicle's left side
# (the wheels' forward-rolling direction); split-ring and output speeds keep the signs of the
# fixed-carrier ratios k_d, k_o (both negative: they turn against the motor).
std_msgs/Header header

uint8 mode                        # realized mode, a ModeState MODE_* code

float64 motor_speed_left          # omega_mL, rad/s
float64 motor_speed_right         # omega_mR, rad/s
float64 motor_torque_left         # realized electromagnetic torque T_mL, mean over the last step, N·m
float64 motor_torque_right        # realized electromagnetic torque T_mR, mean over the last step, N·m
float64 motor_torque_limit_left   # envelope T_lim(omega_mL) the realized torque obeyed over the last step, N·m
float64 motor_torque_limit_right  # envelope T_lim(omega_mR) the realized torque obeyed over the last step, N·m

float64 split_ring_speed_left     # omega_dL, rad/s
float64 split_ring_speed_right    # omega_dR, rad/s
float64 output_speed_left         # omega_oL, rad/s
float64 output_speed_right        # omega_oR, rad/s
float64 wheel_speed_left          # rear-left wheel omega_wL, rad/s
float64 wheel_speed_right         # rear-right wheel omega_wR, rad/s

float64 wheel_torque_left         # T_wL from the static mapping of the realized T_m and T_c (eqs. 15, 20), N·m
float64 wheel_torque_right        # T_wR from the static mapping of the realized T_m and T_c (eqs. 15, 20), N·m
float64 shaft_torque_left         # half-shaft torque on the rear-left wheel T_sL = k_s phi + c_s dphi (eq. 43), N·m
float64 shaft_torque_right        # half-shaft torque on the rear-right wheel T_sR (eq. 43), N·m

float64 clutch_torque_c1          # T_c of C1 (d_L <-> o_R), positive from o_R toward d_L (paper §3.2), mean over the last step, N·m
float64 clutch_torque_c2          # T_c of C2 (d_R <-> o_L), positive from o_L toward d_R (mirror), N·m
float64 clutch_slip_speed_c1      # Delta omega_c1 = omega_dL - omega_oR (eq. 47), rad/s
float64 clutch_slip_speed_c2      # Delta omega_c2 = omega_dR - omega_oL, rad/s
float64 clutch_normal_force_c1    # realized ball-ramp normal force F_N of C1 (eq. 44), N
float64 clutch_normal_force_c2    # realized ball-ramp normal force F_N of C2 (eq. 44), N
bool clutch_locked_c1             # C1 transmits through its lock coupling (eq. 49) and sticks
bool clutch_locked_c2             # C2 transmits through its lock coupling (eq. 49) and sticks
float64 clutch_slip_power         # P_slip of both clutches (eq. 48), mean over the last step, W
float64 clutch_slip_power_c1      # P_slip of C1, W
float64 clutch_slip_power_c2      # P_slip of C2, W
float64 clutch_energy             # slip energy of both clutches since the start, J
float64 clutch_energy_c1          # slip energy of C1 since the start, J
float64 clutch_energy_c2          # slip energy of C2 since the start, J
float64 clutch_temperature_c1     # lumped temperature of C1's wet plate pack (heated by its slip power, cooled to the oil), °C
float64 clutch_temperature_c2     # lumped temperature of C2's wet plate pack, °C
