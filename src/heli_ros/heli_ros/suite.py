"""Which processes make up the suite, for the launch files and ``scripts/run`` alike
(ROS-free: the launch files turn each :class:`NodeSpec` into a launch_ros Node, the run
script into a command line).

One vehicle runs in ``namespace`` (default: none). With ``vehicles`` > 1 each vehicle
``k`` gets the namespace ``heli<k>`` under it, frames prefixed ``heli<k>/`` and its own
controller and pattern; only ``heli1`` publishes ``/clock``; the linearizer and the modal
report serve all of them from ``namespace`` (the vehicles' ``linearize`` and ``trim``
are remapped to them). With ``estimate`` each vehicle also runs the navigation filter
(``heli_navigation estimator``, publishing ``odom/estimate``) and its controller flies on
that estimate instead of the sim's ``odom``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

#: Most vehicles a suite may start.
MAX_VEHICLES = 16
#: The odometry a controller flies on with ``estimate``: the estimator's.
ESTIMATE_TOPIC = 'odom/estimate'
#: Initial conditions the sim's parameter accepts.
INITIAL_CONDITIONS = ('hover', 'body_velocity', 'airspeed')


@dataclass(frozen=True)
class NodeSpec:
    """One process: executable, namespace, parameters and remappings."""

    package: str
    executable: str
    namespace: str = ''
    parameters: dict = field(default_factory=dict)
    remappings: tuple = ()

    def arguments(self, params_file: str | None = None) -> list[str]:
        """The ``--ros-args`` of this node for a command line (``scripts/run``)."""
        args = ['--ros-args']
        if self.namespace:
            args += ['-r', f'__ns:={self.namespace}']
        if params_file:
            args += ['--params-file', params_file]
        for name, value in self.parameters.items():
            text = str(value).lower() if isinstance(value, bool) else str(value)
            args += ['-p', f'{name}:={text}']
        for old, new in self.remappings:
            args += ['-r', f'{old}:={new}']
        return args


def _join(namespace: str, name: str) -> str:
    return '/' + '/'.join(part for part in (namespace.strip('/'), name) if part)


def plan(vehicles: int = 1, namespace: str = '', initial_condition: str = 'hover',
         controller: bool = True, open_loop: bool = False, view: bool = False,
         estimate: bool = False) -> list[NodeSpec]:
    """The nodes of the suite: linearizer, modal_report and per vehicle the sim, with
    ``estimate`` its estimator, and with ``controller`` and not ``open_loop`` hover_hold
    (on the estimate with ``estimate``) and pattern; with ``view`` the live Foxglove view
    of them all. ValueError for a bad argument."""
    if not (isinstance(vehicles, int) and 1 <= vehicles <= MAX_VEHICLES):
        raise ValueError(f'vehicles must be 1 to {MAX_VEHICLES}, got {vehicles!r}')
    if initial_condition not in INITIAL_CONDITIONS:
        raise ValueError(f'initial_condition must be one of {", ".join(INITIAL_CONDITIONS)}, '
                         f'got {initial_condition!r}')
    if any(not (c.isalnum() or c in '_/') for c in namespace) or '//' in namespace:
        raise ValueError(f'namespace must be letters, digits, _ and single /, got {namespace!r}')
    root = _join(namespace, '') if namespace.strip('/') else ''
    shared = [NodeSpec('heli_linearizer', 'linearizer', root),
              NodeSpec('heli_linearizer', 'modal_report', root)]
    nodes = list(shared)
    services = (('linearize', _join(namespace, 'linearize')), ('trim', _join(namespace, 'trim')))
    for k in range(1, vehicles + 1):
        many = vehicles > 1
        ns = _join(namespace, f'heli{k}') if many else root
        sim_params = {'initial_condition': initial_condition}
        if many:
            sim_params.update(frame_prefix=f'heli{k}/', publish_clock=k == 1)
        nodes.append(NodeSpec('heli_dynamics', 'sim', ns, sim_params))
        frames = {'odom_frame': f'heli{k}/odom', 'base_frame': f'heli{k}/base_link'} if many else {}
        if estimate:
            nodes.append(NodeSpec('heli_navigation', 'estimator', ns, dict(frames)))
        if controller and not open_loop:
            remap = services if many else ()
            hold = dict(frames, odom_topic=ESTIMATE_TOPIC) if estimate else dict(frames)
            nodes.append(NodeSpec('heli_control', 'hover_hold', ns, hold, remap))
            nodes.append(NodeSpec('heli_control', 'pattern', ns))
    if view:
        nodes.append(NodeSpec('heli_flight_test', 'view', root))
    return nodes


def _flag(values: dict, name: str) -> bool:
    flag = values.get(name, 'false').strip().lower()
    if flag not in ('true', 'false', '1', '0'):
        raise ValueError(f'launch argument {name} must be true or false, got {flag[:40]!r}')
    return flag in ('true', '1')


def plan_from_launch(values: dict, controller: bool) -> list[NodeSpec]:
    """:func:`plan` from the launch arguments' text (``vehicles``, ``namespace``,
    ``initial_condition``, ``open_loop``, ``view``, ``estimate``); ValueError naming the argument when
    one is not what it must be."""
    text = values['vehicles'].strip()
    if not text.isdigit():
        raise ValueError(f'launch argument vehicles must be a whole number 1 to '
                         f'{MAX_VEHICLES}, got {text[:40]!r}')
    return plan(int(text), values['namespace'], values['initial_condition'], controller,
                _flag(values, 'open_loop'), _flag(values, 'view'), _flag(values, 'estimate'))
