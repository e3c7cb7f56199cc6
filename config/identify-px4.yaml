# heli identify --mapping for a PX4 ULog (.ulg) of a helicopter flown with PX4's
# helicopter mixer. The servo outputs (actuator_servos.control, -1 to 1) become swashplate
# angles with angle [rad] = scale * (value - center): set scale and center from your
# swashplate's geometry (a full servo throw is +-0.3 rad here; measure yours). Which
# control index drives which axis depends on the airframe's mixer: check yours.
inputs:
  delta_coll: {topic: actuator_servos, field: 'control[0]', unit: normalized, scale: 0.3, center: 0.0}
  delta_ped: {topic: actuator_servos, field: 'control[1]', unit: normalized, scale: 0.3, center: 0.0}
  delta_lat: {topic: actuator_servos, field: 'control[2]', unit: normalized, scale: 0.3, center: 0.0}
  delta_long: {topic: actuator_servos, field: 'control[3]', unit: normalized, scale: 0.3, center: 0.0}
rates: {topic: vehicle_angular_velocity, fields: ['xyz[0]', 'xyz[1]', 'xyz[2]'], unit: rad/s}
attitude: {topic: vehicle_attitude, fields: ['q[0]', 'q[1]', 'q[2]', 'q[3]'], unit: quaternion}
velocity: {topic: vehicle_local_position, fields: [vx, vy, vz], unit: m/s, frame: ned}
position: {topic: vehicle_local_position, fields: [x, y, z], unit: m}
