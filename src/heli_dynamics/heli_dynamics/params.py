"""Parameter sets of the X-Cell 60 model: loading, validation and derived constants.

A parameter set is a YAML file with ``parameters`` (each ``{value, unit, source}``)
and ``options`` (the named modelling choices, see :data:`OPTIONS`). A set may name
a ``base`` set and list only what it changes. All values are SI, angles in rad.
"""
from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import yaml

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
}


class ParameterError(ValueError):
    """A parameter set is missing, malformed or out of range."""


@dataclass(frozen=True)
class HeliParams:
    """Constants of the X-Cell 60 model (SI units, rad); see the YAML files for sources."""

    name: str
    rho: float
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


def _read_set(source: str | Path, seen: tuple = ()) -> tuple[dict, dict, dict]:
    """Read a set (resolving ``base``) into (values, units/sources, options)."""
    path = Path(source)
    if not path.suffix:
        path = PARAMS_DIR / f'{source}.yaml'
    if not path.is_file():
        known = ', '.join(sorted(p.stem for p in PARAMS_DIR.glob('*.yaml')))
        raise ParameterError(f'parameter set {source!r} not found (known sets: {known}, or a YAML path)')
    if path.resolve() in seen:
        raise ParameterError(f'parameter set {path} names itself as a base')
    try:
        doc = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        raise ParameterError(f'{path}: not valid YAML: {err}') from err
    if not isinstance(doc, dict):
        raise ParameterError(f'{path}: expected a mapping at the top level')
    values: dict[str, Any] = {}
    meta: dict[str, dict] = {}
    options: dict[str, Any] = {}
    if 'base' in doc:
        values, meta, options = _read_set(doc['base'], seen + (path.resolve(),))
    for key, entry in (doc.get('parameters') or {}).items():
        if key not in _FLOAT_NAMES:
            raise ParameterError(f'{path}: unknown parameter {key!r}')
        if not isinstance(entry, dict) or not {'value', 'unit', 'source'} <= entry.keys():
            raise ParameterError(f'{path}: parameter {key!r} needs value, unit and source')
        value = entry['value']
        if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
            raise ParameterError(f'{path}: parameter {key!r} must be a finite number, got {value!r}')
        values[key] = float(value)
        meta[key] = {'unit': str(entry['unit']), 'source': str(entry['source'])}
    for key, value in (doc.get('options') or {}).items():
        if key not in OPTIONS:
            raise ParameterError(f'{path}: unknown option {key!r} (known: {", ".join(OPTIONS)})')
        if value not in OPTIONS[key]:
            raise ParameterError(f'{path}: option {key!r} must be one of {OPTIONS[key]}, got {value!r}')
        options[key] = value
    values['name'] = str(doc.get('name', path.stem))
    return values, meta, options


def load_params(source: str | Path = DEFAULT_SET, **overrides) -> HeliParams:
    """Load a parameter set by name (``paper``, ``gavrilets``) or YAML path.

    Keyword ``overrides`` replace parameters or options by name (tests, sweeps).
    Raises :class:`ParameterError` with the reason when the set is not usable.
    """
    values, _, options = _read_set(source)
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
        raise ParameterError(f'parameter set {source!r} lacks {", ".join(missing)}')
    positive = ('rho', 'g', 'm', 'I_xx', 'I_yy', 'I_zz', 'Omega_nom', 'R_mr', 'c_mr', 'a_mr',
                'eta_w', 'tau_e', 'R_tr', 'c_tr', 'a_tr', 'n_tr', 'l_tr', 'CT_max_mr', 'CT_max_tr', 'I_rot')
    bad = [key for key in positive if not merged[key] > 0.0]
    if bad:
        raise ParameterError(f'parameter set {source!r}: {", ".join(bad)} must be > 0')
    return HeliParams(**merged)


def describe_params(source: str | Path = DEFAULT_SET) -> dict:
    """Each parameter of a set with its value, unit and source, and the options."""
    values, meta, options = _read_set(source)
    table = {key: {'value': values[key], **meta[key]} for key in _FLOAT_NAMES if key in values}
    return {'name': values['name'], 'parameters': table,
            'options': {key: options.get(key, choices[0]) for key, choices in OPTIONS.items()}}
