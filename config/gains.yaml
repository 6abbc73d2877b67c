# Controller gains derived by `fflight design` from config/design.yaml on the linearized
# Condition One model (thesis Ch. 5-6 print no gains); one section per cascade
# (control/gains.py names each gain). SI units and radians:
# K_v_p [N/(m/s)]; K_v_i, K_zdot, K_z, K_y, K_xi [1/s]; K_ydot [rad/(m/s)];
# K_dpdr [rad/rad, rad/(rad/s)]; T_roll_observer, T_roll_observer_washout, T_xi_d [s];
# roll_model: L_beta, L_p, L_r [1/s^2, 1/s], L_da, L_dr [1/s^2] (the p-dot row of the model);
# steady_aileron [rad]: the aileron's share of the wake's roll trim (the least-thrust trim).
# Achieved (linear design model; the allocation on the nonlinear trim):
#   DQ (pole placement)    t_s     nan s  OS   nan %  zeta  0.90  ok   spec: poles -0.899+0.442j, -0.125  poles: -0.899+0.442j, -0.899-0.442j, -0.125+0.000j
#   climb rate             t_s    14.6 s  OS   4.0 %  zeta  0.82  ok   spec: t_s 15 s, OS < 4 %  poles: -0.758+0.155j, -0.758-0.155j, -0.281+0.000j, -0.032+0.022j
#   auto-thrust            t_s    94.0 s  OS   1.0 %  zeta  0.82  ok   spec: t_s 90 s, OS < 1 %  poles: -0.758+0.155j, -0.758-0.155j, -0.281+0.000j, -0.032+0.022j
#   altitude P             t_s    30.0 s  OS   3.1 %  zeta  1.00  ok   spec: t_s 30 s, OS < 5 %  poles: -0.791+0.206j, -0.791-0.206j, -0.127+0.052j, -0.127-0.052j
#   altitude PID           t_s    30.0 s  OS   0.1 %  zeta  0.92  ok   spec: t_s 30 s, OS < 5 %  poles: -1.076+0.000j, -0.288+0.305j, -0.288-0.305j, -0.140+0.000j
#   DPDR (LQR)             t_s     3.5 s  OS   0.0 %  zeta  0.84  ok   spec: Q 1/1 deg^2, R 1/10 deg^2; roll step t_s about 4 s, no overshoot; Dutch roll -Re p 1.53 1/s (about 1.4, L1584)  poles: -4.525+0.000j, -1.532+1.000j, -1.532-1.000j, -1.017+0.000j
#   roll observer          t_s     3.5 s  OS   0.0 %  zeta  2.37  ok   spec: T 0.5 s, wash-out 20 s: bank 5 s after a unit roll-acceleration step 0.094 rad (the law alone 0.622); roll step as DPDR  poles: -4.525+0.000j, -1.532+1.000j, -1.532-1.000j, -1.017+0.000j
#   cross-track velocity   t_s    10.0 s  OS   0.0 %  zeta  0.94  ok   spec: t_s 10 s, OS < 0.5 %  poles: -4.522+0.000j, -1.612+0.938j, -1.612-0.938j, -0.430+0.159j
#   cross-track P          t_s    30.0 s  OS   0.0 %  zeta  0.97  ok   spec: t_s 30 s, OS < 0.5 %  poles: -4.522+0.000j, -1.610+0.941j, -1.610-0.941j, -0.543+0.000j
#   cross-track PID        t_s    30.0 s  OS   1.1 %  zeta  0.89  ok   spec: t_s 30 s, OS < 5 %  poles: -4.522+0.000j, -1.619+0.937j, -1.619-0.937j, -0.485+0.000j
#   xi-hold                t_s   120.0 s  OS   2.4 %  zeta  1.38  ok   spec: t_s 120 s, OS < 5 %; K_xi = 0.376 x the P law's ultimate gain 0.05927 1/s (thesis 0.125), relative-speed term T_xi_d 25 s  poles: -0.758+0.155j, -0.758-0.155j, -0.279+0.000j, -0.018+0.031j
#   roll-trim allocation   at (1, 0) b: aileron -6.00 deg (bound 6.00), sideslip 1.12 deg, rudder 2.28 deg, delta_T 13.25 kN (10.0 % of thrust): saving 24.64 % against 23.47 % with the aileron at 0 (sideslip 1.43 deg)
longitudinal:
  K_alpha: 0.04711872466646698
  K_q: -1.0205571257956398
  K_zddot_i: -0.0015325537860517906
  K_zddot_f: 0.012260430288414325
  K_zdot: 0.16126557651358037
  K_v_p: 21534.72408958272
  K_v_i: 0.02184351342241979
  K_z: 0.0640197760372882
  K_z_pid_p: 24.115041386293427
  K_z_pid_i: 0.07487177356990964
  K_z_pid_d: 175.93022871611424
lateral:
  K_dpdr:
  - - -10.017848202501124
    - 10.942290281227024
    - 3.0697986302827647
    - 9.022615554693054
  - - 17.705633819183983
    - -5.1549896956864885
    - -13.706205828063197
    - -3.823677746676958
  M_dpdr:
  - - 8.997186719860053
    - -35.56664036849572
  - - -4.385823047884502
    - 41.82012463926415
  G0_dpdr:
  - - 0.09030101668361966
    - -0.04276161848224548
  - - 0.019910718066503706
    - 0.04084534332894097
  roll_model:
  - -2.9086449807082757
  - -0.4435981703659585
  - 0.39844147038858546
  - 0.14385717052600494
  - 0.07350366377241128
  T_roll_observer: 0.5
  T_roll_observer_washout: 20.0
  K_ydot: 0.021898165406819707
  K_y: 0.07081878141968263
  K_y_pid_p: 9.762462060484328
  K_y_pid_i: 0.06750210830265324
  K_y_pid_d: 25.294092462707017
xi_hold:
  K_xi: 0.022255209652554883
  K_xi_ultimate: 0.05926553721381446
  T_xi_d: 25.0
allocation:
  steady_aileron: 0.10471975511965936
