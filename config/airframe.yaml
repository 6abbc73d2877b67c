# Boeing 747 airframe: thesis Appendix A (Tables A.1, A.2, A.4) at the cruise condition
# (12 192 m, Mach 0.8, 236 m/s). Units are in the key names; derivatives are per rad,
# per normalised rate (c/2V or b/2V) and per unit Mach. Choices: docs/model-choices.md.
mass:                      # Table A.2, L2549-L2578
  mass_kg: 288770.0
  Ixx_kg_m2: 24675878.0
  Iyy_kg_m2: 44877559.0
  Izz_kg_m2: 67384129.0
  Ixz_kg_m2: -2115075.0    # listed, neglected by Eq. 3.1 (L646-L650)
geometry:                  # Table A.2
  wing_area_m2: 510.96
  mac_m: 8.32
  span_m: 59.7
  aspect_ratio: 6.95
  tailfin_height_m: 10.3   # b_f / 2
  tailfin_arm_m: 28.7
  tailfin_area_m2: 79.6
  tailfin_root_z_m: -5.9   # above the wing (z down)
  tailplane_span_m: 22.4
  tailplane_arm_m: 29.6
  tailplane_area_m2: 141.0
  tailplane_lift_slope_per_rad: 3.141592653589793
aerodynamics:              # Table A.1, L2526-L2547 (stability axes)
  CD_alpha: 0.426
  CD_M: 0.0275
  CD_beta: 0.02865
  CD_delta: 0.0183         # labelled C_D_delta_a in Table A.1; Eq. 3.10 multiplies delta_R
  CL_alpha: 4.92
  CL_delta_e: 0.367
  CL_M: 0.205
  CL_alpha_dot: 5.91
  CL_q: 6.0
  CY_beta: -0.88
  CY_p: 0.0
  CY_r: 0.0
  CY_delta_a: 0.0
  CY_delta_r: 0.1157
  Cl_beta: -0.277
  Cl_p: -0.334
  Cl_r: 0.3
  Cl_delta_a: 0.0137
  Cl_delta_r: 0.007
  Cm_alpha: -1.033
  Cm_delta_e: -1.45
  Cm_M: 0.166
  Cm_alpha_dot: -6.41
  Cm_q: -24.0
  Cm_delta_r: 0.0802
  Cm_beta: -0.1146
  Cn_beta: 0.195
  Cn_p: -0.0415
  Cn_r: -0.327
  Cn_delta_a: 0.0002
  Cn_delta_r: -0.1256
linearization_point:       # not printed in the thesis (docs/model-choices.md A2): Heffley et al. condition 9
  airspeed_m_s: 236.0
  alpha_deg: 4.6
  CL: 0.660
  CD: 0.0415
  Cm: -0.002715            # calibrated with the density so Cond. One gives delta_E = 0.47 deg
engines:                   # Table A.2; loads Eqs. 3.7-3.8, thesis-compatible form (docs/model-choices.md C1)
  model: thesis
  inboard_m: [27.08, 12.07, 2.8]
  outboard_m: [35.71, 21.15, 2.23]
  cg_x_m: 31.75            # used by the 'physical' model only
  tilt_up_deg: 2.5
  tilt_inboard_deg: 2.0
actuators:                 # Table A.4, L2590-L2596
  elevator: {min_deg: -23.0, max_deg: 17.0, rate_deg_s: 37.0, time_constant_s: 0.07}
  aileron:  {min_deg: -20.0, max_deg: 20.0, rate_deg_s: 40.0, time_constant_s: 0.07}
  rudder:   {min_deg: -25.0, max_deg: 25.0, rate_deg_s: 50.0, time_constant_s: 0.025}
  lag_enabled: false       # the thesis uses saturation and rate limit only (L755)
