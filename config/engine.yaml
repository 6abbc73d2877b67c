# EMUS turbofan engine model, per engine (thesis Ch. 2, L286-L561). The thesis' values
# lived in lost figures: see docs/model-choices.md for each choice.
# Steady-state fuel map through the thesis' two operating points (L2158-L2162):
# 175.8 kN -> 2.91 kg/s and 130 kN -> 2.21 kg/s for four engines.
fuel_flow_offset_kg_s: 0.05577
fuel_flow_per_kN_kg_s: 0.015284
fuel_flow_min_kg_s: 0.1          # fuel-flow actuator saturation (placeholder)
fuel_flow_max_kg_s: 1.2
fuel_flow_rate_kg_s2: 0.2        # fuel-flow actuator rate limit (placeholder)
thrust_min_kN: 5.0               # command range per engine (placeholder)
thrust_max_kN: 70.0
thrust_slew_kN_s: 10.0           # output thrust slew limit (placeholder)
switch_deadband_kN: 0.05         # hysteresis between the acceleration and deceleration sets
acceleration:                    # placeholder dynamics (invented, documented)
  natural_frequency_rad_s: 1.2
  damping: 0.9
  zero_rad_s: 2.0
deceleration:
  natural_frequency_rad_s: 1.0
  damping: 1.0
  zero_rad_s: 2.0
