# heli identify --mapping for an ArduPilot DataFlash log (.bin) of a TradHeli. RCOU holds
# the servo PWM [us]; angle [rad] = scale * (value - center): set center to each servo's
# PWM at zero swashplate angle and scale to the angle per microsecond of your linkage
# (0.0005 rad/us here). Which channel drives which axis is the frame's SERVOn_FUNCTION:
# check yours. XKF1 is EKF3's velocity and position (NKF1 on EKF2).
inputs:
  delta_coll: {topic: RCOU, field: C1, unit: pwm, scale: 0.0005, center: 1500}
  delta_ped: {topic: RCOU, field: C2, unit: pwm, scale: 0.0005, center: 1500}
  delta_lat: {topic: RCOU, field: C3, unit: pwm, scale: 0.0005, center: 1500}
  delta_long: {topic: RCOU, field: C4, unit: pwm, scale: 0.0005, center: 1500}
rates: {topic: IMU, fields: [GyrX, GyrY, GyrZ], unit: rad/s}
attitude: {topic: ATT, fields: [Roll, Pitch, Yaw], unit: deg}
velocity: {topic: XKF1, fields: [VN, VE, VD], unit: m/s, frame: ned}
position: {topic: XKF1, fields: [PN, PE, PD], unit: m}
