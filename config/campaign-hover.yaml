# An example campaign spec (heli_tools.campaign.spec): the hover-hold design's robustness
# to the X-Cell's uncertain mass, inertias, hub stiffness and flapping time constant.
# Values in SI, as the parameter set's; the nominal values are the set's.
name: hover-hold-robustness
parameter_set: gavrilets
runs: 1000
seed: 2026
uncertain:
  m: {distribution: normal, std: 0.4, bounds: [7.0, 9.5]}            # kg, +-5 %
  I_xx: {distribution: uniform, low: 0.15, high: 0.21}                # kg m^2
  I_yy: {distribution: normal, std_fraction: 0.1, bounds: [0.25, 0.45]}
  K_beta: {distribution: normal, std_fraction: 0.15, bounds: [30.0, 80.0]}   # N m/rad
  tau_e: {distribution: choice, values: [0.08, 0.1, 0.12]}           # s
