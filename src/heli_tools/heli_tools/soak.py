"""Soak: the suite under a random mix of good and hostile requests for a long sim time.

Starts ``linearizer``, ``modal_report``, ``sim`` (at ``real_time_factor``), ``hover_hold``
and a recorder (``heli record``) in a private ROS domain, then, until the sim's clock has
covered ``sim_seconds``, sends at random: trim and linearize requests (good ones and
malformed, far, hostile-path ones), ``/sim`` parameter changes (good and bad values,
read-only ones, ``use_sim_time``, run-time rate changes of odom and air_data),
``sim/reset`` (good and out of range), floods of stick commands (NaN and out-of-range
values among them), modal-report requests, and since issue 26 floods of gusts (good and
hostile, and clearing them), bursts of 50 requests at once on every service of the sim and
the linearizer, and foreign odometry (other frames, old stamps) for hover_hold. The actions
are paced by the sim's clock: ``actions_per_second`` a wall second when the sim runs at the
asked factor, proportionally fewer when the machine holds it back, so the mix per sim
second is the same on any machine and a slow one is not sent more than it can answer. A
sim whose clock stops for :data:`STALL` wall seconds (the hostile sticks landed it hard)
gets a good reset from the soak (``recoveries``), and the whole run is bounded in wall
time.

Figures (``run``): requests sent and answered per kind, the peak resident memory of each
node (VmHWM) and its growth after the warm-up, every node alive at the end and exit
codes after SIGINT, and the recorded bag against what the sim published (from the sim
time it was paused at and the publish rates, plus what resets publish) and against what
a second subscriber received alongside, both counted from the moment the recorder had
all its topics (``recorded_fraction``, at least 0.99 to pass).
"""
from __future__ import annotations

import math
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .executables import find_executable, private_domain, start_node, stop_node
from .probes import probe

#: Wall time [s] each request may wait for its answer before it counts as unanswered.
ANSWER_TIMEOUT = 20.0
#: Publish rates [Hz of sim time] of the sim's defaults: what the bag is checked against.
RATES = {'/odom': 50.0, '/imu/data': 100.0, '/clock': 100.0}
#: Wall seconds after the start before the memory baseline is read (compiles, caches).
WARM_UP = 5.0
#: Requests of one burst on one service, sent at once.
BURST = 50
#: Wall time [s] a foreign odometry publisher lives after its last message.
FOREIGN_LIFE = 3.0
#: Wall seconds without the sim's time moving after which the soak resets it: the hostile
#: sticks can land it hard (a stop, which only a reset ends), and its actions, paced by sim
#: time, would then never come again (a fresh clone's soak hung so at 10.5 s until the
#: test's time-out).
STALL = 3.0
HOSTILE_SETS = ('x' * 300, '/etc/passwd', '/etc/hostname.yaml', '../../../etc/x.yaml', 'paper')


def _memory_kb(pid: int) -> dict:
    """VmRSS and VmHWM [kB] of a process (empty when it is gone)."""
    try:
        lines = Path(f'/proc/{pid}/status').read_text().splitlines()
    except OSError:
        return {}
    return {k: int(v.split()[0]) for k, v in (line.split(':', 1) for line in lines)
            if k in ('VmRSS', 'VmHWM')}


class _Driver:
    """The client node that sends the random mix and counts the answers."""

    def __init__(self, node, rng: random.Random):
        from rcl_interfaces.srv import SetParameters
        from rclpy.qos import QoSProfile
        from rosgraph_msgs.msg import Clock
        from std_srvs.srv import SetBool, Trigger

        from heli_msgs.msg import FlightCondition, StickCommand
        from heli_msgs.srv import Gust, Linearize, Reset, Step, Trim
        from heli_ros.services import SERVICE_QUEUE_DEPTH
        self.node, self.rng = node, rng
        self.types = {'trim': Trim, 'linearize': Linearize, 'reset': Reset,
                      'parameters': SetParameters, 'gust': Gust, 'clear_gusts': Trigger,
                      'pause': SetBool, 'step': Step}
        names = {'trim': 'trim', 'linearize': 'linearize', 'parameters': '/sim/set_parameters',
                 'reset': '/sim/reset', 'gust': '/sim/gust', 'clear_gusts': '/sim/clear_gusts',
                 'pause': '/sim/pause', 'step': '/sim/step'}
        # as deep as the servers' queues: a client's answers beyond its own queue are
        # dropped (hardening.md). Depth BURST was not enough: gust floods of 20 and bursts
        # of 50 leave more outstanding, and once the sim answered faster (issue 27) 109 of
        # 1640 gust answers of the minute's soak arrived together beyond it
        deep = QoSProfile(depth=SERVICE_QUEUE_DEPTH)
        self.clients = {kind: node.create_client(self.types[kind], name, qos_profile=deep)
                        for kind, name in names.items()}
        self._foreign = None           # (publisher, wall time to destroy it) of foreign odom
        self.sticks = node.create_publisher(StickCommand, 'cmd_sticks', 100)
        self.modal = node.create_publisher(FlightCondition, 'modal_report/request', 10)
        from nav_msgs.msg import Odometry
        from sensor_msgs.msg import Imu
        self.sim_time = 0.0
        self.recoveries = 0            # good resets of a sim whose time had stopped
        self.recording_from: float | None = None   # sim time the recorder had all topics
        self.received = dict.fromkeys(RATES, 0)
        node.create_subscription(Clock, '/clock', self._on_clock, 1000)
        for topic, kind in (('/odom', Odometry), ('/imu/data', Imu)):
            node.create_subscription(kind, topic, lambda msg, t=topic: self._count(
                t, msg.header.stamp), 1000)
        self.sent: dict = {}
        self.answered: dict = {}
        self.pending: list = []
        self._probes: dict = {}          # kind -> (sent at, future) of its probe

    def _on_clock(self, msg) -> None:
        self.sim_time = msg.clock.sec + 1e-9 * msg.clock.nanosec
        self._count('/clock', msg.clock)

    def _count(self, topic: str, stamp) -> None:
        """Count a message stamped after the recorder had all its topics."""
        start = self.recording_from
        if start is not None and stamp.sec + 1e-9 * stamp.nanosec >= start:
            self.received[topic] += 1

    def watch_recorder(self) -> None:
        """Note the sim time from which the recorder is subscribed to every checked topic
        (and half a second more for the matching)."""
        if self.recording_from is None and all(
                any(i.node_name == 'recorder' for i in
                    self.node.get_subscriptions_info_by_topic(topic)) for topic in RATES):
            self.recording_from = self.sim_time + 0.5

    def ready(self) -> bool:
        """Every service has answered a harmless request (:mod:`.probes`), sent again each
        second until it does: an answer to a client whose answer path the server has not
        matched yet is lost, and the mix must not count such a loss."""
        answered = True
        for kind, client in self.clients.items():
            sent, future = self._probes.get(kind, (None, None))
            if future is not None and future.done():
                continue
            answered = False
            if client.service_is_ready() and (sent is None or time.monotonic() - sent > 1.0):
                # clearing gusts before any is harmless: its request is its own probe
                request = probe(self.types[kind]) or self.types[kind].Request()
                self._probes[kind] = (time.monotonic(), client.call_async(request))
        return answered

    def _condition(self, msg, hostile: bool) -> None:
        rng = self.rng
        if hostile:
            choice = rng.choice(['nan', 'far', 'kind', 'set', 'climb'])
            msg.kind = 7 if choice == 'kind' else 2
            msg.airspeed = {'nan': math.nan, 'far': 1e6}.get(choice, rng.uniform(0, 20))
            msg.flight_path_angle = 2.0 if choice == 'climb' else 0.0   # beyond 90 deg
            if choice == 'set':
                msg.parameter_set = rng.choice(HOSTILE_SETS)
        else:
            msg.kind = 2
            msg.airspeed = round(rng.uniform(0.0, 15.0), 1)   # repeats: the cache is used

    def recover(self) -> None:
        """A good reset (hover at 10 m) of a sim whose time stopped; counted."""
        request = self.types['reset'].Request()
        request.condition.kind, request.altitude = 2, 10.0
        self.recoveries += 1
        self._call('reset', request)

    def _call(self, kind: str, request) -> None:
        self.sent[kind] = self.sent.get(kind, 0) + 1
        self.pending.append((kind, time.monotonic(), self.clients[kind].call_async(request)))

    def _gust(self, hostile: bool):
        from heli_msgs.srv import Gust
        rng = self.rng
        if hostile:
            return Gust.Request(amplitude=[rng.choice([math.nan, math.inf, 1e3, -50.0]), 0.0, 0.0],
                                length=[rng.choice([0.0, -1.0, 1e9, 5.0])] * 3,
                                hold=rng.choice([math.nan, -1.0, math.inf]))
        return Gust.Request(amplitude=[rng.uniform(-1.0, 1.0) for _ in range(3)],
                            length=[rng.uniform(1.0, 20.0)] * 3, hold=rng.uniform(0.0, 10.0))

    def _burst(self) -> None:
        """BURST requests at once to one service, each harmless to the run: the last pause
        resumes, steps are refused (not lockstep), resets are good ones."""
        from std_srvs.srv import SetBool, Trigger

        from heli_msgs.srv import Step
        kind = self.rng.choice(['trim', 'linearize', 'reset', 'gust', 'clear_gusts', 'pause',
                                'step', 'parameters'])
        for k in range(BURST):
            if kind == 'pause':
                request = SetBool.Request(data=k % 2 == 0)     # ends with data=false
            elif kind == 'step':
                request = Step.Request(steps=1)
            elif kind == 'clear_gusts':
                request = Trigger.Request()
            elif kind == 'gust':
                request = self._gust(hostile=k % 3 == 0)
            elif kind == 'parameters':
                request = self._parameters(hostile=k % 3 == 0)
            else:
                request = self.types[kind].Request()
                self._condition(request.condition, hostile=k % 4 == 0)
                if kind == 'reset':
                    request.condition.airspeed = min(request.condition.airspeed, 10.0)
                    request.altitude = 20.0
            self._call(kind, request)

    def _parameters(self, hostile: bool):
        from rclpy.parameter import Parameter
        rng = self.rng
        name, value = rng.choice(
            [('command_timeout', rng.uniform(0.1, 5.0)), ('on_timeout', 'hold_last'),
             ('on_timeout', 'hold_trim'), ('joy_scales', [0.5, -1.0, -1.0, -1.0]),
             ('odom_rate', rng.choice([5.0, 25.0, 50.0, 50.0])),
             ('air_data_rate', rng.choice([10.0, 50.0]))]
            if not hostile else
            [('command_timeout', math.nan), ('on_timeout', 'garbage'),
             ('joy_axes', [100, 0, 3, 4]), ('use_sim_time', True), ('physics_rate', 400.0),
             ('joy_scales', [math.inf, 1.0, 1.0, 1.0]), ('odom_rate', 0.0)])
        return self.types['parameters'].Request(
            parameters=[Parameter(name, value=value).to_parameter_msg()])

    def _foreign_odometry(self) -> None:
        """20 odometry messages of a second publisher (kept for FOREIGN_LIFE s, then
        destroyed, so hover_hold flies again between): other frames or an old stamp."""
        from nav_msgs.msg import Odometry
        if self._foreign is None:
            self._foreign = (self.node.create_publisher(Odometry, 'odom', 10), 0.0)
        publisher = self._foreign[0]
        self._foreign = (publisher, time.monotonic() + FOREIGN_LIFE)
        for k in range(20):
            msg = Odometry()
            msg.header.frame_id, msg.child_frame_id = (('map', 'elsewhere') if k % 2
                                                       else ('odom', 'base_link'))
            msg.header.stamp.sec = max(int(self.sim_time) - 10, 0)
            msg.pose.pose.position.z = 3.0
            msg.pose.pose.orientation.w = 1.0
            publisher.publish(msg)
        self.sent['foreign_odom'] = self.sent.get('foreign_odom', 0) + 20

    def tidy(self) -> None:
        """Destroy the foreign odometry publisher once its time is up."""
        if self._foreign is not None and time.monotonic() > self._foreign[1]:
            self.node.destroy_publisher(self._foreign[0])
            self._foreign = None

    def send_one(self) -> None:
        """One random action."""
        from heli_msgs.msg import FlightCondition, StickCommand
        rng = self.rng
        action = rng.choice(['trim', 'linearize', 'parameters', 'reset', 'sticks', 'modal',
                             'gusts', 'burst', 'foreign_odom'])
        hostile = rng.random() < 0.4
        if action in ('trim', 'linearize'):
            request = self.types[action].Request()
            self._condition(request.condition, hostile)
            if action == 'linearize':
                request.form = 'bogus' if hostile and rng.random() < 0.3 else 'full'
            self._call(action, request)
        elif action == 'parameters':
            self._call('parameters', self._parameters(hostile))
        elif action == 'gusts':
            for _ in range(20):
                self._call('gust', self._gust(rng.random() < 0.3))
            if rng.random() < 0.3:
                self._call('clear_gusts', self.types['clear_gusts'].Request())
        elif action == 'burst':
            self._burst()
        elif action == 'foreign_odom':
            self._foreign_odometry()
        elif action == 'reset':
            request = self.types['reset'].Request()
            self._condition(request.condition, hostile)
            if not hostile:
                request.condition.airspeed = min(request.condition.airspeed, 10.0)
            request.altitude = 1e9 if hostile and rng.random() < 0.5 else rng.uniform(5.0, 50.0)
            self._call('reset', request)
        elif action == 'sticks':
            specials = [math.nan, math.inf, -math.inf, 1e300, 0.0]
            for _ in range(100):
                values = [rng.choice(specials) if hostile and rng.random() < 0.3
                          else rng.uniform(-0.05, 0.15) for _ in range(4)]
                self.sticks.publish(StickCommand(collective=values[0], pedal=values[1],
                                                 lateral=values[2], longitudinal=values[3]))
            self.sent['sticks'] = self.sent.get('sticks', 0) + 100
        else:
            msg = FlightCondition()
            self._condition(msg, hostile)
            self.modal.publish(msg)
            self.sent['modal'] = self.sent.get('modal', 0) + 1

    def pause_sim(self, executor) -> float:
        """Pause the sim and let its last messages arrive; the sim time it stopped at [s]."""
        from std_srvs.srv import SetBool
        pause = self.node.create_client(SetBool, '/sim/pause')
        future = pause.call_async(SetBool.Request(data=True))
        deadline = time.monotonic() + ANSWER_TIMEOUT
        while not future.done() and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.01)
        end = time.monotonic() + 1.0
        while time.monotonic() < end:
            executor.spin_once(timeout_sec=0.01)
        return self.sim_time

    def collect(self) -> int:
        """Count the answers that came; returns how many waited beyond ANSWER_TIMEOUT."""
        still, late = [], 0
        for kind, sent, future in self.pending:
            if future.done():
                self.answered[kind] = self.answered.get(kind, 0) + 1
            elif time.monotonic() - sent > ANSWER_TIMEOUT:
                late += 1
            else:
                still.append((kind, sent, future))
        self.pending = still
        return late


def _bag_counts(bag: Path, since: float | None = None) -> dict:
    """Messages per topic of a bag, only those logged at or after ``since`` [s] when given."""
    from rosbags.highlevel import AnyReader

    from heli_flight_test.bag_types import typestore
    with AnyReader([bag], default_typestore=typestore()) as reader:
        if since is None:
            return {c.topic: c.msgcount for c in reader.connections}
        counts: dict = {}
        for conn, _, _ in reader.messages(start=int(since * 1e9)):
            counts[conn.topic] = counts.get(conn.topic, 0) + 1
        return counts


def run(sim_seconds: float = 3600.0, real_time_factor: float = 10.0, seed: int = 1,
        actions_per_second: float = 20.0, out: Path | None = None, progress=None) -> dict:
    """Soak the suite (see the module doc); the figures as a dict, ``passed`` among them."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    rng = random.Random(seed)
    work = Path(out) if out else Path(tempfile.mkdtemp(prefix='heli-soak-'))
    work.mkdir(parents=True, exist_ok=True)
    bag = work / 'bag'
    with private_domain():
        logs = {name: (work / f'{name}.log').open('w') for name in
                ('linearizer', 'modal_report', 'sim', 'hover_hold', 'recorder')}
        nodes = {'linearizer': start_node('heli_linearizer', 'linearizer',
                                          output=logs['linearizer']),
                 'modal_report': start_node('heli_linearizer', 'modal_report',
                                            output=logs['modal_report']),
                 'sim': start_node('heli_dynamics', 'sim',
                                   f'real_time_factor:={real_time_factor}', output=logs['sim']),
                 'hover_hold': start_node('heli_control', 'hover_hold',
                                          output=logs['hover_hold'])}
        heli = find_executable('heli_tools', 'heli')
        nodes['recorder'] = subprocess.Popen([str(heli), 'record', '--out', str(bag)],
                                             stdout=logs['recorder'], stderr=subprocess.STDOUT)
        context = Context()
        rclpy.init(context=context)
        node = rclpy.create_node('heli_soak', context=context)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        driver = _Driver(node, rng)
        late, baseline, alive = 0, {}, {}
        started = time.monotonic()
        try:
            while not driver.ready() and time.monotonic() - started < 60.0:
                executor.spin_once(timeout_sec=0.05)
            # sim seconds between two actions; a sim that fell behind gets no catch-up burst
            period, next_action = real_time_factor / actions_per_second, driver.sim_time
            reported = 0.0
            moved = (driver.sim_time, time.monotonic())     # sim time, when it last moved
            # a wall bound: a sim that cannot get on ends the soak (reached says so)
            ends = time.monotonic() + 5.0 * sim_seconds / real_time_factor + 120.0
            while driver.sim_time < sim_seconds and time.monotonic() < ends:
                executor.spin_once(timeout_sec=0.002)
                if driver.sim_time > moved[0]:
                    moved = (driver.sim_time, time.monotonic())
                elif time.monotonic() - moved[1] > STALL:
                    driver.recover()
                    moved = (driver.sim_time, time.monotonic())
                if driver.sim_time >= next_action:
                    driver.send_one()
                    next_action = max(next_action + period, driver.sim_time)
                late += driver.collect()
                driver.tidy()
                driver.watch_recorder()
                if not baseline and time.monotonic() - started > WARM_UP:
                    baseline = {n: _memory_kb(p.pid).get('VmRSS', 0) for n, p in nodes.items()}
                if any(p.poll() is not None for p in nodes.values()):
                    break
                if progress and driver.sim_time - reported >= sim_seconds / 20:
                    reported = driver.sim_time
                    progress(driver.sim_time, sim_seconds)
            deadline = time.monotonic() + ANSWER_TIMEOUT
            while driver.pending and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.01)
                late += driver.collect()
            late += len(driver.pending)
            alive = {n: p.poll() is None for n, p in nodes.items()}
            memory = {n: _memory_kb(p.pid) for n, p in nodes.items()}
            reached = driver.pause_sim(executor)
        finally:
            executor.shutdown()
            node.destroy_node()
            rclpy.shutdown(context=context)
            # the recorder first, so it has all the sim published
            codes = {n: stop_node(nodes[n], 15.0) for n in
                     ('recorder', 'hover_hold', 'sim', 'modal_report', 'linearizer')}
            for log in logs.values():
                log.close()
    recorded = _bag_counts(bag) if (bag / 'metadata.yaml').exists() else {}
    expected = {t: int(reached * rate) + 1 for t, rate in RATES.items()}
    since = driver.recording_from
    recorded_since = _bag_counts(bag, since) if recorded and since is not None else {}
    fraction = {t: recorded_since.get(t, 0) / max(driver.received[t], 1) for t in RATES}
    growth = {n: (memory[n].get('VmRSS', 0) - baseline.get(n, 0)) / 1024.0 for n in nodes}
    figures = {
        'sim_seconds': reached, 'wall_seconds': time.monotonic() - started,
        'sent': driver.sent, 'answered': driver.answered, 'unanswered': late,
        'recoveries': driver.recoveries,
        'alive': alive, 'exit_codes': codes,
        'peak_rss_mb': {n: m.get('VmHWM', 0) / 1024.0 for n, m in memory.items()},
        'rss_growth_mb': growth,
        'bag_complete': bool(recorded), 'recorded': recorded,
        'recording_from_s': since, 'recorded_since': recorded_since,
        'received_alongside': driver.received, 'expected_from_sim_time': expected,
        'recorded_fraction': fraction,
        'work_dir': str(work),
    }
    figures['passed'] = bool(all(alive.values()) and late == 0 and recorded
                             and all(c == 0 for c in codes.values())
                             and all(g < 200.0 for g in growth.values())
                             and all(f >= 0.99 for f in fraction.values())
                             and reached >= sim_seconds)
    return figures


def main(args) -> int:
    """``heli soak``: print the figures (JSON with --json); exit 0 when the soak passed."""
    import json

    def progress(now, total):
        print(f'soak: {now:7.0f} / {total:.0f} s of sim time', file=sys.stderr, flush=True)

    figures = run(args.sim_seconds, args.real_time_factor, args.seed, out=args.out,
                  progress=progress)
    print(json.dumps(figures, indent=2))
    return 0 if figures['passed'] else 1
