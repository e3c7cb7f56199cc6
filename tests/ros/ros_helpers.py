"""Helpers the ROS tests share: start the sim, collect topics, call services, step."""
from conftest import executable, spin_until

#: What the tests written before the sensor models expect: exact sensors, no servos. A
#: test of the node's defaults passes ``sensor_noise=True, servo_dynamics=True``.
TRUTH = {'sensor_noise': False, 'servo_dynamics': False}


def sim(spawn, **params):
    """Start the sim with ROS parameters ``params`` (over :data:`TRUTH`)."""
    params = {**TRUTH, **params}
    argv = [executable('heli_dynamics', 'sim'), '--ros-args']
    for key, value in params.items():
        argv += ['-p', f'{key}:={str(value).lower() if isinstance(value, bool) else value}']
    return spawn(*argv)


def collect(node, msg_type, topic, qos=10):
    """A list that fills with the messages of ``topic``."""
    box = []
    node.create_subscription(msg_type, topic, box.append, qos)
    return box


#: Wall time [s] a new client waits after service_is_ready(): that turns true once the
#: request path is matched, and an answer sent before the answer path matches can be lost
#: (docs/hardening.md; seen once in about ten fresh-clone runs).
SETTLE = 1.0


def client(node, srv_type, name, timeout=20.0, depth=10):
    """A service client, once the service is there and discovery has settled; ``depth`` is
    its queue (a client bursting many requests needs one as deep as the burst: answers that
    arrive together beyond it are dropped, docs/hardening.md)."""
    from rclpy.qos import QoSProfile
    client = node.create_client(srv_type, name, qos_profile=QoSProfile(depth=depth))
    assert spin_until(node, client.service_is_ready, timeout), f'{name} did not appear'
    spin_until(node, lambda: False, SETTLE)
    return client


def call(node, client, request, timeout=20.0):
    """Call a service and wait for the answer."""
    future = client.call_async(request)
    assert spin_until(node, future.done, timeout), 'service did not answer'
    return future.result()


def step(node, steps):
    """Advance a lockstep sim by ``steps`` physics steps."""
    from heli_msgs.srv import Step
    stepper = getattr(node, '_step_client', None) or node.create_client(Step, '/sim/step')
    node._step_client = stepper
    if not stepper.service_is_ready():      # a new sim: wait for it, and let discovery settle
        assert spin_until(node, stepper.service_is_ready, 20.0), '/sim/step did not appear'
        spin_until(node, lambda: False, SETTLE)
    reply = call(node, stepper, Step.Request(steps=steps))
    assert reply.success, reply.message
    return reply


def set_sim_parameters(node, **values):
    """Set /sim parameters at run time; the SetParametersResult of each, in order."""
    from rcl_interfaces.srv import SetParameters
    from rclpy.parameter import Parameter
    setter = getattr(node, '_set_client', None) or client(node, SetParameters,
                                                          '/sim/set_parameters')
    node._set_client = setter
    request = SetParameters.Request(parameters=[Parameter(k, value=v).to_parameter_msg()
                                                for k, v in values.items()])
    return call(node, setter, request).results
