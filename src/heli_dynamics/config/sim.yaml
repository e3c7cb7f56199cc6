# Parameters of the suite's nodes; pass with --ros-args --params-file (installed to share/heli_dynamics/config/sim.yaml).
# The keys /**/<node> apply in any namespace (many vehicles: /heli1/sim, /heli2/sim, ...).
/**/sim:
  ros__parameters:
    parameter_set: gavrilets      # paper, gavrilets or a YAML parameter file
    initial_condition: hover      # hover, body_velocity or airspeed
    initial_airspeed: 0.0         # [m/s] (airspeed)
    initial_climb_deg: 0.0        # [deg] (airspeed)
    initial_altitude: 5.0         # [m] above the ground; 0 = at rest on it
    physics_rate: 200.0           # [Hz] RK4 fixed step (see docs/model.md for the accuracy test)
    odom_rate: 50.0               # [Hz of sim time]
    imu_rate: 100.0               # [Hz of sim time]
    clock_rate: 100.0             # [Hz of sim time]
    air_data_rate: 50.0           # [Hz of sim time]
    real_time_factor: 1.0         # 0 = as fast as possible
    lockstep: false               # true: advance only on ~/step
    command_timeout: 0.5          # [s of sim time] without commands before on_timeout acts
    on_timeout: hold_trim         # hold_trim or hold_last
    wind_speed: 0.0               # [m/s] steady wind (at 20 ft with the log profile); run-time
    wind_from_deg: 0.0            # [deg] where it blows from, clockwise from north
    wind_profile: constant        # constant or log (MIL-F-8785C)
    turbulence: none              # none, light, moderate, severe (Dryden, MIL-F-8785C)
    turbulence_sigma: 0.0         # [m/s] explicit sigma_w; 0 = from the level
    turbulence_seed: 0            # the same seed gives the same air
    odom_frame: odom
    base_frame: base_link
    imu_frame: imu_link
    # sensors and actuators (docs/sensors.md); odom stays the ground truth
    sensor_noise: true            # false: every sensor reads the truth
    sensor_seed: 0                # the same seed gives the same readings
    gps_rate: 5.0                 # [Hz of sim time] gps/fix and gps/vel
    baro_rate: 50.0               # [Hz of sim time]
    mag_rate: 50.0                # [Hz of sim time]
    altimeter_rate: 20.0          # [Hz of sim time]
    actuators_rate: 50.0          # [Hz of sim time]
    gps_frame: gps_link
    baro_frame: baro_link
    mag_frame: mag_link
    altimeter_frame: altimeter_link
    origin_latitude_deg: 42.3601  # NED origin (WGS-84): the MIT campus
    origin_longitude_deg: -71.0942
    geoid_height: 0.0             # [m] geoid above the ellipsoid at the origin
    magnetic_date: '2025-01-01'   # IGRF-14 epoch of the magnetometer's field
    mag_hard_iron: [0.0, 0.0, 0.0]   # [T] x, y, z in the FLU sensor frame
    gps_dropout: false            # true: no fix (run-time)
    servo_dynamics: true          # false: the sticks act on the swashplate at once
    servo_delay: 0.02             # [s] transport delay
    servo_travel_time: 0.2        # [s] full travel (slew limit)
/**/modal_report:
  ros__parameters:
    parameter_set: gavrilets
    initial_condition: hover
    form: full
/**/linearizer:
  ros__parameters:
    default_parameter_set: gavrilets
    # parameter_dirs: [/path/to/sets]   # folders whose YAML sets requests may name
    #                                   # (besides the installed ones; default none)
/**/hover_hold:
  ros__parameters:
    parameter_set: gavrilets      # of the linear models asked for and of the control limits
    schedule_speeds: [0.0, 2.5, 5.0, 7.5, 10.0, 12.5]   # [m/s] gain-schedule points
    odom_rate: 50.0               # [Hz] must match sim.odom_rate: one control step per odom
    odom_topic: odom              # the odometry flown on: odom (the truth) or an estimate's
    max_speed: 2.5                # [m/s] reference speed towards a position setpoint
    max_accel: 1.0                # [m/s^2] reference acceleration
/**/estimator:
  ros__parameters:
    # the sim's site, which the navigation filter must know: keep these equal to /**/sim's
    parameter_set: gavrilets
    origin_latitude_deg: 42.3601
    origin_longitude_deg: -71.0942
    geoid_height: 0.0
    magnetic_date: '2025-01-01'
    mag_rate: 50.0                # [Hz] the sim's mag_rate (its per-sample noise)
    publish_rate: 50.0            # [Hz] of odom/estimate: hover_hold's odom_rate
