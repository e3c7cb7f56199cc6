"""Servos against [G15]'s transfer functions: step and frequency response, the delay,
the slew and travel limits; the simulator flying the servos' positions."""
import math

import numpy as np
import pytest
from scipy import signal

from heli_dynamics import labels
from heli_dynamics.actuators import Servos, ServoSpec, bank
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.simulator import Simulator

DT = 0.005
LIMITS = (0.2, 0.4, 0.1, 0.1)
WIDE = (10.0,) * 4   # travel limits far away: the linear part alone


def _gavrilets_tf(channel):
    """[G15] section 15.5, written from the formula: (num, den) in s."""
    if channel == labels.PED:
        wn, zeta = 2 * math.pi * 7.0, 0.6
        return [wn * wn], [1.0, 2 * zeta * wn, wn * wn]
    wn, zeta = 36.0, 0.5
    num = np.polymul([1 / 104.0, 1.0], [wn * wn])
    den = np.polymul([1 / 33.0, 1.0], [1.0, 2 * zeta * wn, wn * wn])
    return num, den


def _linear_servos(delay=0.0):
    return Servos(ServoSpec(delay=delay, travel_time=1e-6), DT, WIDE)   # slew limit out of reach


@pytest.mark.parametrize('channel', range(4))
def test_step_response_matches_the_transfer_function(channel):
    servos = _linear_servos()
    command = np.zeros(4)
    command[channel] = 0.05
    out = np.array([servos.step(command)[channel] for _ in range(200)])
    t = DT * np.arange(200)
    _, expected = signal.step(_gavrilets_tf(channel), T=t)
    # the step is held from t = 0, so the zero-order hold is exact at the samples: the
    # discretization agrees with the continuous response to rounding (1e-9 of 0.05)
    np.testing.assert_allclose(out, 0.05 * expected, atol=1e-10)


@pytest.mark.parametrize('channel', range(4))
@pytest.mark.parametrize('frequency', [1.0, 5.0, 15.0])
def test_frequency_response_matches_the_transfer_function(channel, frequency):
    servos = _linear_servos()
    w = 2 * math.pi * frequency
    t = DT * np.arange(int(4.0 / DT))
    out = []
    for tk in t:
        command = np.zeros(4)
        command[channel] = 0.01 * math.sin(w * (tk + DT / 2))   # centred on the held step
        out.append(servos.step(command)[channel])
    out = np.array(out)
    keep = t > 1.0   # transients decay with 1/(zeta wn) = 0.06 s, 1/33 s
    basis = np.column_stack([np.sin(w * t[keep]), np.cos(w * t[keep])])
    (a, b), *_ = np.linalg.lstsq(basis, out[keep], rcond=None)
    gain, phase = math.hypot(a, b) / 0.01, math.atan2(b, a)
    h = np.polyval(_gavrilets_tf(channel)[0], 1j * w) / np.polyval(_gavrilets_tf(channel)[1], 1j * w)
    # a command sampled mid-step and held has the sine's phase and, at the sine's
    # frequency, the hold's sinc(w dt / 2) gain (0.9 % at 15 Hz); the rest is at the
    # aliases, which the fit ignores. The positions are exact at the samples: 0.1 %, 0.1 deg
    hold = math.sin(w * DT / 2) / (w * DT / 2)
    assert gain == pytest.approx(abs(h) * hold, rel=0.001)
    assert phase == pytest.approx(np.angle(h), abs=math.radians(0.1))


def test_the_delay_shifts_the_response_by_whole_steps():
    plain, delayed = _linear_servos(), _linear_servos(delay=0.02)
    command = np.array([0.05, 0.0, 0.0, 0.0])
    a = [plain.step(command)[0] for _ in range(100)]
    b = [delayed.step(command)[0] for _ in range(100)]
    assert b[:4] == [0.0] * 4 and b[4:] == pytest.approx(a[:96], abs=1e-15)


def test_the_slew_limit_bounds_the_reference_speed():
    spec = ServoSpec(delay=0.0, travel_time=0.2)
    servos = Servos(spec, DT, LIMITS)
    speed = 2 * LIMITS[0] / spec.travel_time
    references = []
    for _ in range(40):
        servos.step([LIMITS[0], 0.0, 0.0, 0.0])
        references.append(servos.reference[0])
    steps = np.diff([0.0, *references])
    assert np.max(steps) == pytest.approx(speed * DT, rel=1e-12)
    assert references[-1] == LIMITS[0]      # it arrives, after travel_time / 2
    assert np.argmax(np.isclose(references, LIMITS[0])) == pytest.approx(0.1 / DT - 1, abs=1)


def test_commands_beyond_travel_are_clamped():
    servos = Servos(ServoSpec(delay=0.0), DT, LIMITS)
    for _ in range(400):
        position = servos.step([1.0, -1.0, 1.0, -1.0])
    np.testing.assert_allclose(position, [0.2, -0.4, 0.1, -0.1], atol=1e-6)


def test_bank_names_the_servo_states():
    _, _, c, names, units = bank(ServoSpec())
    assert names[:3] == ('delta_coll_servo', 'delta_coll_servo_rate', 'delta_coll_servo_lead')
    assert 'delta_ped_servo' in names and len(names) == 11 == len(units) == c.shape[1]


def test_bad_servo_parameters_are_refused():
    with pytest.raises(ValueError, match='positive'):
        ServoSpec(wn=-1.0)
    with pytest.raises(ValueError, match='delay'):
        ServoSpec(delay=math.nan)


@pytest.fixture(scope='module')
def model():
    return XCellModel(load_params('gavrilets'))


def test_simulator_with_servos_holds_the_trim_and_lags_a_command(model):
    plain = Simulator(model, DT)
    servoed = Simulator(model, DT, servos=Servos(ServoSpec(), DT, model.input_limits))
    for sim in (plain, servoed):
        sim.reset(FlightCondition.hover(), 20.0)
        sim.step(100)
    # at trim the servos sit at the trim inputs: the same flight to rounding
    np.testing.assert_allclose(servoed.state, plain.state, atol=1e-9)
    command = plain.inputs.copy()
    command[labels.LAT] += 0.02
    for sim in (plain, servoed):
        sim.set_inputs(command)
        sim.step(4)
    # after 4 steps (20 ms, the delay) the servo has not moved; without servos it acts at once
    assert servoed.inputs[labels.LAT] == pytest.approx(servoed.trim_inputs[labels.LAT], abs=1e-12)
    assert plain.inputs[labels.LAT] == command[labels.LAT]
    assert servoed.commands[labels.LAT] == command[labels.LAT]
