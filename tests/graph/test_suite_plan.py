"""The suite's process plan that the launch files and scripts/run share."""
import pytest

from heli_ros.suite import MAX_VEHICLES, NodeSpec, plan, plan_from_launch


def _by(nodes, executable):
    return [n for n in nodes if n.executable == executable]


def test_one_vehicle_is_the_five_processes_of_scripts_run():
    nodes = plan()
    assert [(n.package, n.executable, n.namespace) for n in nodes] == [
        ('heli_linearizer', 'linearizer', ''), ('heli_linearizer', 'modal_report', ''),
        ('heli_dynamics', 'sim', ''), ('heli_control', 'hover_hold', ''),
        ('heli_control', 'pattern', '')]
    assert _by(nodes, 'sim')[0].parameters == {'initial_condition': 'hover'}
    assert [n.executable for n in plan(open_loop=True)] == ['linearizer', 'modal_report', 'sim']
    assert [n.executable for n in plan(controller=False)] == ['linearizer', 'modal_report', 'sim']


def test_many_vehicles_get_namespaces_prefixes_one_clock_and_the_shared_services():
    nodes = plan(vehicles=3, namespace='fleet')
    sims = _by(nodes, 'sim')
    assert [s.namespace for s in sims] == ['/fleet/heli1', '/fleet/heli2', '/fleet/heli3']
    assert [s.parameters['frame_prefix'] for s in sims] == ['heli1/', 'heli2/', 'heli3/']
    assert [s.parameters['publish_clock'] for s in sims] == [True, False, False]
    assert [n.namespace for n in _by(nodes, 'linearizer')] == ['/fleet']
    holds = _by(nodes, 'hover_hold')
    assert all(dict(h.remappings) == {'linearize': '/fleet/linearize', 'trim': '/fleet/trim'}
               for h in holds)
    assert [h.parameters['odom_frame'] for h in holds] == ['heli1/odom', 'heli2/odom', 'heli3/odom']
    # the odometry gate checks both frames (issue 26)
    assert [h.parameters['base_frame'] for h in holds] == [f'heli{k}/base_link' for k in (1, 2, 3)]


def test_command_line_arguments():
    spec = NodeSpec('heli_dynamics', 'sim', '/heli2', {'publish_clock': False, 'x': 1.5},
                    (('linearize', '/linearize'),))
    assert spec.arguments('/p.yaml') == [
        '--ros-args', '-r', '__ns:=/heli2', '--params-file', '/p.yaml', '-p',
        'publish_clock:=false', '-p', 'x:=1.5', '-r', 'linearize:=/linearize']


@pytest.mark.parametrize('arguments, says', [
    ({'vehicles': 0}, 'vehicles'), ({'vehicles': MAX_VEHICLES + 1}, 'vehicles'),
    ({'vehicles': '3'}, 'vehicles'), ({'initial_condition': 'upside_down'}, 'initial_condition'),
    ({'namespace': 'a b'}, 'namespace'), ({'namespace': 'a//b'}, 'namespace')])
def test_bad_arguments_are_refused_with_the_reason(arguments, says):
    with pytest.raises(ValueError, match=says):
        plan(**arguments)


@pytest.mark.parametrize('name, value', [('vehicles', 'abc'), ('vehicles', '-1'),
                                         ('vehicles', '2.5'), ('open_loop', 'maybe'),
                                         ('view', 'maybe')])
def test_bad_launch_arguments_name_the_argument(name, value):
    """Issue 26: vehicles:=abc failed with "invalid literal for int() with base 10"."""
    values = {'vehicles': '1', 'namespace': '', 'initial_condition': 'hover',
              'open_loop': 'false', name: value}
    with pytest.raises(ValueError, match=f'launch argument {name} must be'):
        plan_from_launch(values, controller=True)


def test_launch_arguments_plan_the_suite():
    values = {'vehicles': '2', 'namespace': '', 'initial_condition': 'hover', 'open_loop': '0'}
    assert plan_from_launch(values, True) == plan(2)
    with_view = plan_from_launch(dict(values, view='true'), True)
    assert with_view == plan(2, view=True) == plan(2) + [NodeSpec('heli_flight_test', 'view')]


def test_estimate_adds_the_filter_and_flies_the_controller_on_it():
    """Issue 40: estimate:=true / scripts/run --estimate."""
    nodes = plan(estimate=True)
    assert [n.executable for n in nodes] == ['linearizer', 'modal_report', 'sim', 'estimator',
                                             'hover_hold', 'pattern']
    hold = next(n for n in nodes if n.executable == 'hover_hold')
    assert hold.parameters['odom_topic'] == 'odom/estimate'
    assert '-p' in hold.arguments() and 'odom_topic:=odom/estimate' in hold.arguments()
    assert [n.executable for n in plan(open_loop=True, estimate=True)] == [
        'linearizer', 'modal_report', 'sim', 'estimator']
    fleet = [n for n in plan(vehicles=2, estimate=True) if n.executable == 'estimator']
    assert [(n.namespace, n.parameters) for n in fleet] == [
        (f'/heli{k}', {'odom_frame': f'heli{k}/odom', 'base_frame': f'heli{k}/base_link'})
        for k in (1, 2)]
    values = {'vehicles': '1', 'namespace': '', 'initial_condition': 'hover',
              'open_loop': 'false', 'estimate': 'true'}
    assert plan_from_launch(values, True) == nodes
    assert 'odom_topic' not in next(n for n in plan() if n.executable == 'hover_hold').parameters
    with pytest.raises(ValueError, match='launch argument estimate must be'):
        plan_from_launch(dict(values, estimate='maybe'), True)
