"""Parameter sets of the X-Cell 60 model: loading, validation and derived constants.

A parameter set is a YAML file with ``parameters`` (each ``{value, unit, source}``)
and ``options`` (the named modelling choices, see :data:`OPTIONS`). A set may name
a ``base`` set (a name, or a path relative to its own folder) and list only what it
changes. All values are SI, angles in rad. Files are read with limits (size, base
depth, no YAML aliases), and errors name keys and types, never file contents.
"""
from __future__ import annotations

import functools
import hashlib
import math
from collections import namedtuple
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from . import strict_yaml
from .physics.atmosphere import ALTITUDE_RANGE, isa

PARAMS_DIR = Path(__file__).with_name('params')
#: The suite's default: the MIT model with the physically consistent options.
DEFAULT_SET = 'gavrilets'

#: Modelling choices where the paper, [G15] and physics disagree: option -> allowed values.
#: The first value of each tuple is the default (the physically consistent one).
OPTIONS = {
    'lateral_flapping_sign': ('physical', 'as_printed'),     # G3
    'horizontal_fin_sign': ('physical', 'as_printed'),       # G4
    'fuselage_downwash': ('download', 'as_printed'),         # G5
    'tail_rotor_torque_axis': ('pitch', 'yaw'),              # G6
    'tau_e_model': ('constant', 'lock_number'),              # G2
    'governor': (False, True),
    'ground_effect': ('cheeseman_bennett', 'none'),
    'vortex_ring_model': ('johnson', 'momentum'),
}


class ParameterError(ValueError):
    """A parameter set is missing, malformed or out of range."""


@dataclass(frozen=True)
class HeliParams:
    """Constants of the X-Cell 60 model (SI units, rad); see the YAML files for sources."""

    name: str
    field_elevation: float
    temperature_offset: float
    g: float
    m: float
    I_xx: float
    I_yy: float
    I_zz: float
    Omega_nom: float
    R_mr: float
    c_mr: float
    a_mr: float
    CD0_mr: float
    CT_max_mr: float
    eta_w: float
    K_beta: float
    h_mr: float
    tau_e: float
    gamma_fb: float
    A_dlon: float
    B_dlat: float
    K_mu: float
    R_tr: float
    c_tr: float
    a_tr: float
    CD0_tr: float
    CT_max_tr: float
    n_tr: float
    l_tr: float
    h_tr: float
    pedal_offset: float
    S_vf: float
    CLa_vf: float
    eps_vf: float
    S_ht: float
    CLa_ht: float
    l_ht: float
    K_lambda_max: float
    S_x: float
    S_y: float
    S_z: float
    P_max: float
    P_idle: float
    K_p: float
    K_i: float
    I_rot: float
    coll_max: float
    lon_max: float
    lat_max: float
    ped_max: float
    lateral_flapping_sign: str
    horizontal_fin_sign: str
    fuselage_downwash: str
    tail_rotor_torque_axis: str
    tau_e_model: str
    governor: bool
    ground_effect: str
    vortex_ring_model: str

    # derived constants -------------------------------------------------------
    @property
    def sigma_mr(self) -> float:
        """Main-rotor solidity 2c/(pi R), two blades [-]."""
        return 2.0 * self.c_mr / (math.pi * self.R_mr)

    @property
    def sigma_tr(self) -> float:
        """Tail-rotor solidity 2c/(pi R), two blades [-]."""
        return 2.0 * self.c_tr / (math.pi * self.R_tr)

    @property
    def f_t(self) -> float:
        """Vertical-fin blockage factor of the tail rotor, paper eq. (17) [-]."""
        return 1.0 - 0.75 * self.S_vf / (math.pi * self.R_tr ** 2)

    @property
    def g_i(self) -> float:
        """Wake-geometry ratio where the tail first enters the MR wake, eq. (18) [-]."""
        return (self.l_tr - self.R_mr - self.R_tr) / self.h_tr

    @property
    def g_f(self) -> float:
        """Wake-geometry ratio where the tail is fully in the MR wake, eq. (18) [-]."""
        return (self.l_tr - self.R_mr + self.R_tr) / self.h_tr

    @property
    def rho(self) -> float:
        """Air density at the field elevation [kg/m^3] (ISA with the temperature offset)."""
        return isa(self.field_elevation, self.temperature_offset)[2]

    @property
    def weight(self) -> float:
        """Weight m g [N]."""
        return self.m * self.g

    # the options as flags, the form the model's functions read them in
    @property
    def physical_lateral_flapping(self) -> bool:
        """Option lateral_flapping_sign is ``physical`` (G3)."""
        return self.lateral_flapping_sign == 'physical'

    @property
    def physical_horizontal_fin(self) -> bool:
        """Option horizontal_fin_sign is ``physical`` (G4)."""
        return self.horizontal_fin_sign == 'physical'

    @property
    def fuselage_download(self) -> bool:
        """Option fuselage_downwash is ``download`` (G5)."""
        return self.fuselage_downwash == 'download'

    @property
    def tail_rotor_torque_in_pitch(self) -> bool:
        """Option tail_rotor_torque_axis is ``pitch`` (G6)."""
        return self.tail_rotor_torque_axis == 'pitch'

    @property
    def lock_number_tau_e(self) -> bool:
        """Option tau_e_model is ``lock_number`` (G2)."""
        return self.tau_e_model == 'lock_number'

    @property
    def cheeseman_bennett(self) -> bool:
        """Option ground_effect is ``cheeseman_bennett``."""
        return self.ground_effect == 'cheeseman_bennett'

    @property
    def johnson_inflow(self) -> bool:
        """Option vortex_ring_model is ``johnson``."""
        return self.vortex_ring_model == 'johnson'

    def as_tuple(self):
        """The numbers, derived constants and option flags as a named tuple of floats and
        bools: the form the model's functions take, compiled or not (:mod:`.jit`); no
        strings, which would cost ~50 us to pass into compiled code. Cached."""
        cached = self.__dict__.get('_tuple')
        if cached is None:
            cached = ParamsTuple(**{name: getattr(self, name) for name in _TUPLE_FIELDS})
            object.__setattr__(self, '_tuple', cached)
        return cached


#: Derived constants and option flags the model reads as attributes: HeliParams' properties.
_DERIVED = tuple(name for name, value in vars(HeliParams).items() if isinstance(value, property))
_TUPLE_FIELDS = [f.name for f in fields(HeliParams) if f.type != 'str'] + list(_DERIVED)
ParamsTuple = namedtuple('ParamsTuple', _TUPLE_FIELDS)  # type: ignore[misc]  # fields from HeliParams

_FLOAT_NAMES = tuple(f.name for f in fields(HeliParams)
                     if f.name != 'name' and f.name not in OPTIONS)
#: The numeric parameters of a set, by name.
PARAMETER_NAMES = _FLOAT_NAMES


#: Largest |temperature offset| from the standard day [K] a set may give.
TEMPERATURE_OFFSET_MAX = 60.0

#: Largest parameter-set file read [bytes] (the installed sets are about 6 kB).
MAX_FILE_BYTES = 64 * 1024
#: Longest parameter-set name or path accepted [characters].
MAX_NAME_LENGTH = 255
#: Deepest chain of ``base`` sets.
MAX_BASE_DEPTH = 8


def known_sets() -> list[str]:
    """Names of the installed parameter sets."""
    return sorted(p.stem for p in PARAMS_DIR.glob('*.yaml'))


def _unavailable(source, reason: str, restricted: bool) -> ParameterError:
    """Why a set cannot be read. For a remote request (``restricted``) one answer whatever
    the reason, so that it does not tell whether a path exists or what is in it."""
    shown = str(source)[:60] + ('...' if len(str(source)) > 60 else '')
    known = ', '.join(known_sets())
    if restricted:
        return ParameterError(f'parameter set {shown!r} is not available (known sets: {known}, '
                              'or a YAML file in an allowed folder)')
    return ParameterError(f'parameter set {shown!r} {reason} (known sets: {known}, or the path '
                          'of a .yaml file)')


def resolve_set(source: str | Path, allowed_dirs=None, relative_to: Path | None = None) -> Path:
    """The file of a parameter set: a name of :func:`known_sets` or a ``.yaml`` path
    (relative to ``relative_to`` when given). With ``allowed_dirs`` (remote requests), a
    path must lie inside one of them after resolving links. ParameterError otherwise."""
    text, restricted = str(source), allowed_dirs is not None
    if not text or len(text) > MAX_NAME_LENGTH or not text.isprintable():
        raise _unavailable(text[:60], f'is not a usable name (1 to {MAX_NAME_LENGTH} printable '
                           'characters)', restricted)
    path = Path(text)
    if not path.suffix:
        if path.name != text or text not in known_sets():
            raise _unavailable(text, 'not found', restricted)
        return PARAMS_DIR / f'{text}.yaml'
    if path.suffix not in ('.yaml', '.yml'):
        raise _unavailable(text, 'is not a .yaml file', restricted)
    if relative_to is not None and not path.is_absolute():
        path = relative_to / path
    try:
        path = path.resolve(strict=True)
    except (OSError, RuntimeError):
        raise _unavailable(text, 'not found', restricted) from None
    if restricted and not any(path.is_relative_to(Path(d).resolve())
                              for d in [PARAMS_DIR, *allowed_dirs]):
        raise _unavailable(text, 'is outside the allowed folders', restricted)
    if not path.is_file():
        raise _unavailable(text, 'is not a file', restricted)
    return path


@functools.lru_cache(maxsize=32)
def _parse(data: bytes):
    """The YAML document of a file's bytes, parsed once per content (32 at most, each at
    most MAX_FILE_BYTES: a service reads its sets' files on every request to notice a
    change, and parsing them each time would cost 10 ms). Callers must not change it."""
    return strict_yaml.parse(data)


def _load_yaml(path: Path, source, restricted: bool) -> tuple[dict, str]:
    """The top-level mapping of a set file, read within the size limit, and the SHA-256
    of the bytes read."""
    try:
        data = strict_yaml.read_limited(path, MAX_FILE_BYTES)
        doc = _parse(data)
    except OSError:
        raise _unavailable(source, 'cannot be read', restricted) from None
    except strict_yaml.StrictYAMLError as err:
        raise ParameterError(f'{path.name}: {err}') from None
    if not isinstance(doc, dict):
        raise ParameterError(f'{path.name}: expected a mapping at the top level')
    return doc, hashlib.sha256(data).hexdigest()


def _section(doc: dict, name: str, path: Path) -> dict:
    section = doc.get(name) or {}
    if not isinstance(section, dict):
        raise ParameterError(f'{path.name}: {name!r} must be a mapping, got a '
                             f'{type(section).__name__}')
    return section


def _read_set(source: str | Path, allowed_dirs=None, relative_to: Path | None = None,
              seen: tuple = ()) -> tuple[dict, dict, dict, tuple]:
    """Read a set (resolving ``base``) into (values, units/sources, options, files), where
    ``files`` are the (path, SHA-256) of every file read. Messages name keys and types,
    never a file's contents."""
    path = resolve_set(source, allowed_dirs, relative_to)
    if path in seen:
        raise ParameterError(f'parameter set {path.name} names itself as a base')
    if len(seen) >= MAX_BASE_DEPTH:
        raise ParameterError(f'parameter set {path.name}: more than {MAX_BASE_DEPTH} base sets')
    doc, digest = _load_yaml(path, source, allowed_dirs is not None)
    values: dict[str, Any] = {}
    meta: dict[str, dict] = {}
    options: dict[str, Any] = {}
    files: tuple = ()
    if 'base' in doc:
        if not isinstance(doc['base'], str):
            raise ParameterError(f'{path.name}: base must be a set name or a YAML path')
        values, meta, options, files = _read_set(doc['base'], allowed_dirs, path.parent,
                                                 seen + (path,))
    for key, entry in _section(doc, 'parameters', path).items():
        if key == 'rho':
            raise ParameterError(f"{path.name}: 'rho' is no longer a parameter: the density "
                                 'follows the ISA atmosphere; give field_elevation (the density '
                                 'altitude) and temperature_offset instead (docs/air.md)')
        if key not in _FLOAT_NAMES:
            raise ParameterError(f"{path.name}: 'parameters' holds a name that is not a model "
                                 "parameter (heli params lists them)")
        if not isinstance(entry, dict) or not {'value', 'unit', 'source'} <= entry.keys():
            raise ParameterError(f'{path.name}: parameter {key!r} needs value, unit and source')
        value = entry['value']
        if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
            shown = repr(value) if isinstance(value, (int, float)) else f'a {type(value).__name__}'
            raise ParameterError(f'{path.name}: parameter {key!r} must be a finite number, '
                                 f'got {shown}')
        values[key] = float(value)
        meta[key] = {'unit': str(entry['unit'])[:40], 'source': str(entry['source'])}
    for key, value in _section(doc, 'options', path).items():
        if key not in OPTIONS:
            raise ParameterError(f"{path.name}: 'options' holds a name that is not an option "
                                 f'(known: {", ".join(OPTIONS)})')
        if not isinstance(value, (str, bool)) or value not in OPTIONS[key]:
            raise ParameterError(f'{path.name}: option {key!r} must be one of {OPTIONS[key]}')
        options[key] = value
    values['name'] = str(doc.get('name', path.stem))[:MAX_NAME_LENGTH]
    return values, meta, options, files + ((str(path), digest),)


def fingerprint(source: str | Path = DEFAULT_SET, allowed_dirs=None) -> tuple:
    """The (path, SHA-256) of every file a set is read from: a cache key that changes when
    any of them changes. ParameterError as :func:`load_params`."""
    return _read_set(source, allowed_dirs)[3]


#: Parameters that must be > 0 in any set (a campaign's distributions must keep them so).
POSITIVE = ('g', 'm', 'I_xx', 'I_yy', 'I_zz', 'Omega_nom', 'R_mr', 'c_mr', 'a_mr', 'eta_w',
            'tau_e', 'R_tr', 'c_tr', 'a_tr', 'n_tr', 'l_tr', 'CT_max_mr', 'CT_max_tr', 'I_rot')


def load_params(source: str | Path = DEFAULT_SET, allowed_dirs=None, **overrides) -> HeliParams:
    """Load a parameter set by name (``paper``, ``gavrilets``) or YAML path; with
    ``allowed_dirs``, paths only inside those folders (see :func:`resolve_set`).

    Keyword ``overrides`` replace parameters or options by name (tests, sweeps).
    Raises :class:`ParameterError` with the reason when the set is not usable.
    """
    values, _, options, _ = _read_set(source, allowed_dirs)
    merged: dict[str, Any] = {key: choices[0] for key, choices in OPTIONS.items()}
    merged.update(options)
    merged.update(values)
    for key, value in overrides.items():
        if key in OPTIONS and value not in OPTIONS[key]:
            raise ParameterError(f'option {key!r} must be one of {OPTIONS[key]}, got {value!r}')
        if key not in OPTIONS and key not in _FLOAT_NAMES:
            raise ParameterError(f'unknown parameter {key!r}')
        merged[key] = value
    missing = [key for key in _FLOAT_NAMES if key not in merged]
    if missing:
        more = ', ...' if len(missing) > 4 else ''
        raise ParameterError(f'parameter set {Path(str(source)).name!r} lacks {len(missing)} '
                             f'parameters ({", ".join(missing[:4])}{more}): give them or a base set')
    bad = [key for key in POSITIVE if not merged[key] > 0.0]
    if bad:
        raise ParameterError(f'parameter set {Path(str(source)).name!r}: {", ".join(bad)} '
                             'must be > 0')
    low, high = ALTITUDE_RANGE
    if not low <= merged['field_elevation'] <= high - 1000.0:
        raise ParameterError(f'field_elevation must be {low:g} to {high - 1000.0:g} m, got '
                             f"{merged['field_elevation']:g}")
    if not -TEMPERATURE_OFFSET_MAX <= merged['temperature_offset'] <= TEMPERATURE_OFFSET_MAX:
        raise ParameterError(f'temperature_offset must be within +-{TEMPERATURE_OFFSET_MAX:g} K, '
                             f"got {merged['temperature_offset']:g}")
    return HeliParams(**merged)


def describe_params(source: str | Path = DEFAULT_SET) -> dict:
    """Each parameter of a set with its value, unit and source, and the options."""
    values, meta, options, _ = _read_set(source)
    table = {key: {'value': values[key], **meta[key]} for key in _FLOAT_NAMES if key in values}
    return {'name': values['name'], 'parameters': table,
            'options': {key: options.get(key, choices[0]) for key, choices in OPTIONS.items()}}
