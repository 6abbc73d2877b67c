# Bizinos wake interaction model (thesis §3.8, Table A.3, L2580-L2587).
core_radius_b: 0.03            # mu = r_c / b, Burnham-Hallock core (L820)
downwash_gradient: 0.502       # d(epsilon)/d(alpha) at the tailplane
cg_position_mac: 0.25          # h
ac_position_mac: 0.25          # h0
section_lift_slope_per_rad: 6.283185307179586   # c_l_alpha = 2 pi
follower_lift: isolated        # C_L^k in dC_D, dC_n: 'isolated' or 'total' (docs/model-choices.md D4)
