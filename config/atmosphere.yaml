# Cruise atmosphere (thesis L759, L787). 'calibrated' reproduces Table 4.1 to its printed
# rounding; 'isa' uses the ISA density at altitude_m (0.30156 kg/m^3). docs/model-choices.md.
altitude_m: 12192.0
density_model: calibrated
density_kg_m3: 0.30502
gravity_m_s2: 9.81
