# An example campaign (heli campaign config/campaign-hover.yaml --out DIR; docs/campaign.md):
# the hover-hold design's robustness to what is not known exactly about the X-Cell, in
# moderate turbulence. Values in SI, as the parameter set's; the nominal values are the set's.
name: hover-hold-robustness
parameter_set: gavrilets
runs: 1000
seed: 2026
uncertain:
  m: {distribution: normal, std: 0.4, bounds: [7.0, 9.5]}            # kg, +-5 %
  I_xx: {distribution: uniform, low: 0.15, high: 0.21}                # kg m^2
  I_yy: {distribution: normal, std_fraction: 0.1, bounds: [0.25, 0.45]}
  I_zz: {distribution: normal, std_fraction: 0.1, bounds: [0.2, 0.4]}
  K_beta: {distribution: normal, std_fraction: 0.15, bounds: [30.0, 80.0]}   # N m/rad
  tau_e: {distribution: choice, values: [0.08, 0.1, 0.12]}           # s
  cg_down: {distribution: uniform, low: -0.02, high: 0.02}           # m, CG height
  servo_wn: {distribution: normal, std_fraction: 0.15, bounds: [20.0, 50.0]}  # rad/s
  wind_speed: {distribution: uniform, low: 0.0, high: 3.0}           # m/s
  wind_from_deg: {distribution: uniform, low: 0.0, high: 360.0}
flight:
  duration: 30.0          # s
  altitude: 10.0          # m above the ground, hover trim
  physics_rate: 100.0     # Hz (docs/campaign.md: the accuracy against 200 Hz)
  control_rate: 50.0      # Hz, the hover_hold node's (odometry rate)
  hold_window: [2.0, 10.0]
  setpoints:
    - {time: 10.0, north: 2.0}       # a 2 m step north, from the start
  settle_band: 0.2        # m
controller: {type: lqr_hold}
air: {turbulence: moderate}
actuators: {servo_dynamics: true}
requirements:
  hold_error_max: {max: 0.5}         # m
  settling_time: {max: 6.0}          # s (the reference alone takes about 2.8 s)
  overshoot: {max: 0.2}
  stability_margin: {min: 0.1}       # 1/s
