"""A learned policy as a file of numbers, flown in numpy: the multilayer perceptron that
``heli train`` exports (its mean action), the observation normalization it trained with,
and the sticks its actions stand for. No torch at flight time.

The file is a numpy ``.npz`` (read with ``allow_pickle=False``):

==================  =====================================================================
key                 content
==================  =====================================================================
format              ``heli-mlp-1``
observation         the observation it flies on: ``truth`` (13, :mod:`.observation`),
                    ``estimate`` (the same 13 of a navigation filter's estimate,
                    heli_gym.estimate) or ``sensors`` (21, heli_gym.sensing)
activation          ``tanh`` or ``relu``, of every hidden layer (the last is linear)
w0, b0, w1, ...     the layers: w_k (outputs x inputs), b_k (outputs); the observation
                    in, 4 out
obs_mean, obs_std   the observation's normalization: (obs - mean) / std, clipped to obs_clip
obs_clip            the clip of the normalized observation
trim_inputs         the sticks at action 0 [rad], input order (collective, pedal, lat, lon)
input_limits        the sticks at action +-1 about 0 [rad] (the model's input limits)
control_rate        [Hz] actions a second
altitude            [m] the hover it was trained at, above ground
provenance          how it was made (the command, the seed)
==================  =====================================================================
"""
from __future__ import annotations

import io
import zipfile
from collections.abc import Callable
from typing import Any

import numpy as np

from heli_dynamics import files

from .observation import OBSERVATION_SIZE

FORMAT = 'heli-mlp-1'
#: The observations a policy can fly on, and their sizes.
OBSERVATIONS = {'truth': OBSERVATION_SIZE, 'estimate': OBSERVATION_SIZE, 'sensors': 21}


def _relu(z: np.ndarray) -> np.ndarray:
    return np.maximum(z, 0.0)


ACTIVATIONS: dict[str, Callable[[np.ndarray], np.ndarray]] = {'tanh': np.tanh, 'relu': _relu}
#: Bounds on what a file may ask for (a policy file is input like any other).
MAX_FILE_BYTES = 16 * 2**20
MAX_LAYERS = 8
MAX_WIDTH = 1024
ACTIONS = 4


#: Largest member of a policy file, uncompressed [bytes]: the widest layer in float64.
MAX_MEMBER_BYTES = MAX_WIDTH * MAX_WIDTH * 8 + 4096
#: Most bytes all the members read may hold together, uncompressed.
MAX_READ_BYTES = 4 * MAX_FILE_BYTES
#: The members a policy has: nothing else in a file is read.
KEYS = frozenset({'format', 'observation', 'activation', 'obs_mean', 'obs_std', 'obs_clip',
                  'trim_inputs', 'input_limits', 'control_rate', 'altitude', 'provenance'}
                 | {f'{name}{k}' for name in 'wb' for k in range(MAX_LAYERS + 1)})


def _array(raw: bytes, key: str) -> np.ndarray:
    """The .npy member ``raw``, checked before any allocation: a real floating array or a
    text, of as many bytes as its header claims."""
    stream = io.BytesIO(raw)
    try:
        header = {(1, 0): np.lib.format.read_array_header_1_0,
                  (2, 0): np.lib.format.read_array_header_2_0}[np.lib.format.read_magic(stream)]
        shape, fortran, dtype = header(stream)
    except (KeyError, ValueError, SyntaxError, TypeError, OverflowError, MemoryError):
        raise ValueError(f'not a policy file (.npz): member {key} is not an array') from None
    if dtype.kind not in 'fU' or dtype.fields is not None or dtype.subdtype is not None:
        raise ValueError(f'not a policy file (.npz): {key} must be real floating numbers or '
                         f'a text, not {dtype.name}')
    count = int(np.prod(shape, dtype=object))
    if count * dtype.itemsize != len(raw) - stream.tell():
        raise ValueError(f'not a policy file (.npz): member {key} holds fewer or more bytes '
                         'than its header claims')
    values = np.frombuffer(raw, dtype=dtype, count=count, offset=stream.tell())
    return values.reshape(shape, order='F' if fortran else 'C')


def _members(data: bytes) -> dict:
    """The arrays of the npz ``data`` that a policy has (:data:`KEYS`), each bounded by
    its uncompressed size in the zip's directory and again as it is read."""
    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
    except (zipfile.BadZipFile, ValueError, EOFError):
        raise ValueError('not a policy file (.npz): not a zip archive of arrays (a .npy or '
                         'other file)') from None
    arrays, total = {}, 0
    with archive:
        for info in archive.infolist()[:len(KEYS) + 16]:
            key = info.filename[:-4] if info.filename.endswith('.npy') else None
            if key not in KEYS or key in arrays:
                continue
            total += info.file_size
            if info.file_size > MAX_MEMBER_BYTES or total > MAX_READ_BYTES:
                raise ValueError(f'member {key} of the policy file is {info.file_size} bytes '
                                 f'uncompressed, more than a policy holds ({MAX_MEMBER_BYTES} '
                                 f'a member, {MAX_READ_BYTES} in all)')
            try:
                with archive.open(info) as member:
                    raw = member.read(info.file_size + 1)
            except (zipfile.BadZipFile, OSError, ValueError, EOFError, NotImplementedError,
                    RuntimeError):
                raise ValueError(f'not a policy file (.npz): member {key} is damaged') from None
            if len(raw) != info.file_size:
                raise ValueError(f'not a policy file (.npz): member {key} is not the size '
                                 'its directory says')
            arrays[key] = _array(raw, key)
    return arrays


def _floats(data, key: str) -> np.ndarray:
    value = data[key]
    if value.dtype.kind != 'f':
        raise ValueError(f'{key} must be real floating numbers')
    return value.astype(float)


def _number(data, key: str, low: float, high: float) -> float:
    value = _floats(data, key)
    if value.shape != () or not (np.isfinite(value) and low <= value <= high):
        raise ValueError(f'{key} must be one number from {low:g} to {high:g}')
    return float(value)


def _text(data, key: str) -> str:
    value = data[key]
    if value.dtype.kind != 'U' or value.shape != ():
        raise ValueError(f'{key} must be a text')
    return str(value[()])[:500]


class MlpPolicy:
    """A policy file, checked: :meth:`act` maps an observation to an action in [-1, 1],
    :meth:`sticks` to the stick angles [rad]."""

    def __init__(self, path):
        try:
            data = files.read_regular(path, MAX_FILE_BYTES)
        except files.FileRefused as err:
            raise ValueError(f'not a policy file: {err}') from None
        except (OSError, TypeError, ValueError) as err:
            raise ValueError(f'cannot read the policy file: {err.__class__.__name__}') from None
        self._check(_members(data))

    def _check(self, data: dict) -> None:
        missing = sorted({'format', 'observation', 'activation', 'w0', 'b0', 'obs_mean',
                          'obs_std', 'obs_clip', 'trim_inputs', 'input_limits',
                          'control_rate', 'altitude'} - set(data))
        if missing:
            raise ValueError(f'the policy file lacks {", ".join(missing)}')
        if _text(data, 'format') != FORMAT:
            raise ValueError(f'the policy file is not of format {FORMAT}')
        self.observation = _text(data, 'observation')
        if self.observation not in OBSERVATIONS:
            raise ValueError(f'the policy file\'s observation must be one of '
                             f'{", ".join(OBSERVATIONS)}')
        activation = _text(data, 'activation')
        if activation not in ACTIVATIONS:
            raise ValueError(f'activation must be one of {", ".join(ACTIVATIONS)}')
        self._activation = ACTIVATIONS[activation]
        self.layers: list[tuple[np.ndarray, np.ndarray]] = []
        width = size = OBSERVATIONS[self.observation]
        while f'w{len(self.layers)}' in data:
            k = len(self.layers)
            if k == MAX_LAYERS:
                raise ValueError(f'more than {MAX_LAYERS} layers')
            w = _floats(data, f'w{k}')
            b = _floats(data, f'b{k}') if f'b{k}' in data else np.zeros(0)
            if w.ndim != 2 or w.shape[1] != width or not 1 <= w.shape[0] <= MAX_WIDTH \
                    or b.shape != (w.shape[0],):
                raise ValueError(f'layer {k} must be w{k} (outputs x {width}) and b{k} '
                                 f'(outputs), at most {MAX_WIDTH} wide; got {w.shape} and {b.shape}')
            if not (np.all(np.isfinite(w)) and np.all(np.isfinite(b))):
                raise ValueError(f'layer {k} has weights that are not finite')
            self.layers.append((w, b))
            width = w.shape[0]
        if width != ACTIONS:
            raise ValueError(f'the last layer must give {ACTIONS} actions, got {width}')
        self.obs_mean = self._vector(data, 'obs_mean', size)
        self.obs_std = self._vector(data, 'obs_std', size)
        if np.any(self.obs_std <= 0.0):
            raise ValueError('obs_std must be positive')
        self.obs_clip = _number(data, 'obs_clip', 1e-3, 1e6)
        self.trim_inputs = self._vector(data, 'trim_inputs', ACTIONS)
        self.input_limits = self._vector(data, 'input_limits', ACTIONS)
        if np.any(self.input_limits <= 0.0) or np.any(np.abs(self.trim_inputs) > self.input_limits):
            raise ValueError('input_limits must be positive and hold trim_inputs')
        self.control_rate = _number(data, 'control_rate', 1.0, 1000.0)
        self.altitude = _number(data, 'altitude', 1.0, 1000.0)
        self.provenance = _text(data, 'provenance') if 'provenance' in data else ''

    @staticmethod
    def _vector(data: dict, key: str, n: int) -> np.ndarray:
        value = _floats(data, key)
        if value.shape != (n,) or not np.all(np.isfinite(value)):
            raise ValueError(f'{key} must be {n} finite numbers, got shape {value.shape}')
        return value

    def act(self, observation) -> np.ndarray:
        """The action (4, in [-1, 1]) for one observation, or a row of actions per row of
        observations."""
        z = np.clip((np.asarray(observation, dtype=float) - self.obs_mean) / self.obs_std,
                    -self.obs_clip, self.obs_clip)
        for w, b in self.layers[:-1]:
            z = self._activation(z @ w.T + b)
        w, b = self.layers[-1]
        return np.clip(z @ w.T + b, -1.0, 1.0)

    def sticks(self, action) -> np.ndarray:
        """The stick angles [rad] of ``action``."""
        return sticks_of(action, self.trim_inputs, self.input_limits)


def sticks_of(actions, trim_inputs, input_limits) -> np.ndarray:
    """The stick angles [rad] of actions in [-1, 1] (one or a row per vehicle), the
    environments' map: the trim plus the action times the input limit, within the limits."""
    return np.clip(trim_inputs + np.asarray(actions) * input_limits, -input_limits, input_limits)


def save(path, layers, activation: str, obs_mean, obs_std, obs_clip: float, trim_inputs,
         input_limits, control_rate: float, altitude: float, provenance: str,
         observation: str = 'truth') -> None:
    """Write a policy file (the table above); ``layers``: (w, b) pairs, input first."""
    arrays: dict[str, Any] = {
        f'{name}{k}': np.asarray(value, dtype=np.float32 if name == 'w' else np.float64)
        for k, (w, b) in enumerate(layers) for name, value in (('w', w), ('b', b))}
    arrays.update(format=np.str_(FORMAT), observation=np.str_(observation),
                  activation=np.str_(activation), obs_mean=np.asarray(obs_mean, dtype=float),
                  obs_std=np.asarray(obs_std, dtype=float), obs_clip=float(obs_clip),
                  trim_inputs=np.asarray(trim_inputs, dtype=float),
                  input_limits=np.asarray(input_limits, dtype=float),
                  control_rate=float(control_rate), altitude=float(altitude),
                  provenance=np.str_(provenance))
    np.savez(path, **arrays)
