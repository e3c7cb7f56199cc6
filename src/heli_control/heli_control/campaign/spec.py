"""A campaign spec: its YAML form, checked before anything runs, and the draws of each
run, from the campaign seed and the run's index alone (so a run's values do not depend
on which worker draws them, or in which order). docs/campaign.md describes every key.

Top level: ``name``, ``runs``, ``seed``, ``parameter_set``, ``uncertain``, and the
optional sections ``flight``, ``controller``, ``air``, ``actuators`` (:mod:`.sections`)
and ``requirements`` (a bound per metric of :data:`.metrics.METRICS`).

Each uncertain quantity (a parameter of the set, or one of
:data:`.sections.EXTRA_UNCERTAIN`) has one distribution:

* ``normal``: ``mean`` (default: the set's value) and ``std`` >= 0, or ``std_fraction``
  of the mean; optional ``bounds: [low, high]`` truncate it;
* ``uniform``: ``low`` < ``high``;
* ``choice``: ``values``, a non-empty list, drawn with equal weight.

A parameter that must be positive (:data:`heli_dynamics.params.POSITIVE`) must keep a
distribution that cannot reach zero (a normal needs a lower bound above zero); the extra
quantities must keep within their ranges.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from scipy.special import ndtr, ndtri

from heli_dynamics import strict_yaml
from heli_dynamics.params import PARAMETER_NAMES, POSITIVE, HeliParams, fingerprint, load_params

from .checks import SpecError, mapping, number, shown, unknown_keys
from .metrics import METRICS
from .sections import EXTRA_UNCERTAIN, SERVO_FIELDS, FlightSpec, flight_spec

#: The top-level keys of a spec file and whether each is required.
KEYS = {'name': True, 'parameter_set': False, 'runs': True, 'seed': False, 'uncertain': True,
        'flight': False, 'controller': False, 'air': False, 'actuators': False,
        'requirements': False}
KINDS = ('normal', 'uniform', 'choice')
#: Most runs one campaign may ask for.
MAX_RUNS = 1_000_000
#: Width of the bounds [standard deviations] under which a truncated normal is drawn
#: as the uniform it then is.
FLAT_SPAN = 1e-3
#: Largest spec file read [bytes].
MAX_SPEC_BYTES = 1_000_000


@dataclass(frozen=True)
class Distribution:
    """One uncertain parameter's distribution (SI units, as the parameter set's)."""

    name: str
    kind: str
    mean: float = math.nan
    std: float = 0.0
    low: float = -math.inf
    high: float = math.inf
    values: tuple = ()

    def draw(self, rng: np.random.Generator) -> float:
        """One value."""
        if self.kind == 'choice':
            return float(self.values[rng.integers(len(self.values))])
        if self.kind == 'uniform':
            return float(rng.uniform(self.low, self.high))
        if self.std == 0.0:
            return self.mean
        a, b = (self.low - self.mean) / self.std, (self.high - self.mean) / self.std
        if b - a < FLAT_SPAN:
            # bounds within a thousandth of a standard deviation: the density between
            # them is flat to 1e-7, and the inversion below would lose every digit (a std
            # of 1e20 drew the mean every time)
            return float(rng.uniform(self.low, self.high))
        # inversion of the normal CDF between the bounds, on the lower tail (where ndtr
        # keeps its relative accuracy): a truncated normal in two ufunc calls
        if a > 0.0:
            return float(self.mean - self.std * ndtri(rng.uniform(ndtr(-b), ndtr(-a))))
        return float(self.mean + self.std * ndtri(rng.uniform(ndtr(a), ndtr(b))))


@dataclass(frozen=True)
class Requirement:
    """A metric's bound: a run passes when ``low`` <= value <= ``high`` (NaN fails)."""

    metric: str
    low: float = -math.inf
    high: float = math.inf

    def met(self, value: float) -> bool:
        """True when ``value`` is within the bounds."""
        return bool(self.low <= value <= self.high)


@dataclass(frozen=True)
class CampaignSpec:
    """A checked campaign: the set, the number of runs, the seed, the distributions, the
    flight and the requirements."""

    name: str
    parameter_set: str
    runs: int
    seed: int
    uncertain: tuple = field(default_factory=tuple)
    flight: FlightSpec = field(default_factory=lambda: flight_spec({}))
    requirements: tuple = ()
    params: HeliParams | None = None
    document: dict = field(default_factory=dict)
    parameter_digests: tuple = ()      # SHA-256 of each file the set is read from

    def sample(self, index: int) -> dict:
        """The uncertain quantities of run ``index`` (0-based), from the seed and the index."""
        if not 0 <= index < self.runs:
            raise SpecError(f'run index must be 0 to {self.runs - 1}, got {index}')
        rng = np.random.default_rng(np.random.SeedSequence([self.seed, index]))
        return {d.name: d.draw(rng) for d in self.uncertain}

    def turbulence_seed(self, index: int) -> int:
        """The turbulence seed of run ``index``: a stream of its own, from the seed and the
        index (an integer, as the sim's ``turbulence_seed`` parameter takes)."""
        return int(np.random.SeedSequence([self.seed, index, 1]).generate_state(1)[0])

    def with_runs(self, runs: int) -> 'CampaignSpec':
        """The same campaign with another number of runs (its runs keep their draws)."""
        if isinstance(runs, bool) or not isinstance(runs, int) or not 1 <= runs <= MAX_RUNS:
            raise SpecError(f'runs must be an integer 1 to {MAX_RUNS}, got {shown(runs)}')
        return replace(self, runs=runs)


def _distribution(name: str, entry, nominal: float) -> Distribution:
    where = f'uncertain.{name}'
    if not isinstance(entry, dict):
        raise SpecError(f'{where} must be a mapping with a distribution, got {shown(entry)}')
    kind = entry.get('distribution')
    if kind not in KINDS:
        raise SpecError(f'{where}.distribution must be one of {", ".join(KINDS)}, got {shown(kind)}')
    allowed = {'normal': {'distribution', 'mean', 'std', 'std_fraction', 'bounds'},
               'uniform': {'distribution', 'low', 'high'},
               'choice': {'distribution', 'values'}}[kind]
    extra = unknown_keys(entry, allowed)
    if extra:
        raise SpecError(f'{where}: {extra} not allowed for a {kind} '
                        f'(allowed: {", ".join(sorted(allowed))})')
    if kind == 'choice':
        values = entry.get('values')
        if not isinstance(values, list) or not values:
            raise SpecError(f'{where}.values must be a non-empty list, got {shown(values)}')
        numbers = tuple(number(f'{where}.values[{k}]', v) for k, v in enumerate(values))
        return Distribution(name, kind, values=numbers, low=min(numbers), high=max(numbers))
    if kind == 'uniform':
        low, high = (number(f'{where}.{key}', entry.get(key)) for key in ('low', 'high'))
        if not low < high:
            raise SpecError(f'{where}: low must be below high, got {low} and {high}')
        if not math.isfinite(high - low):
            raise SpecError(f'{where}: the width high - low must be a finite number, got '
                            f'{low:g} to {high:g}')
        return Distribution(name, kind, low=low, high=high)
    mean = number(f'{where}.mean', entry.get('mean', nominal))
    if 'std' in entry and 'std_fraction' in entry:
        raise SpecError(f'{where}: give std or std_fraction, not both')
    if 'std_fraction' in entry:
        std = number(f'{where}.std_fraction', entry['std_fraction']) * abs(mean)
    else:
        std = number(f'{where}.std', entry.get('std'))
    if std < 0.0:
        raise SpecError(f'{where}: the standard deviation must be >= 0, got {std}')
    bounds = entry.get('bounds', [-math.inf, math.inf])
    if not isinstance(bounds, list) or len(bounds) != 2:
        raise SpecError(f'{where}.bounds must be [low, high], got {shown(bounds)}')
    low, high = (number(f'{where}.bounds', b, finite=False) for b in bounds)
    if not low < high or math.isnan(low) or math.isnan(high):
        raise SpecError(f'{where}.bounds: low must be below high, got {shown(bounds)}')
    if not low <= mean <= high:
        raise SpecError(f'{where}: the mean {mean} lies outside the bounds {shown(bounds)}')
    return Distribution(name, kind, mean=mean, std=std, low=low, high=high)


def parse(document, allowed_dirs=()) -> CampaignSpec:
    """A :class:`CampaignSpec` from the parsed YAML ``document``, whose ``parameter_set``
    is an installed set or a file in ``allowed_dirs``; SpecError with the reason
    (an unknown key or parameter, a bad distribution, one that can make a positive
    parameter zero or negative, a bad count or seed)."""
    if not isinstance(document, dict):
        raise SpecError(f'a campaign spec is a mapping, got {type(document).__name__}')
    unknown = unknown_keys(document, KEYS)
    if unknown:
        raise SpecError(f'unknown keys {unknown} (allowed: {", ".join(KEYS)})')
    missing = [key for key, required in KEYS.items() if required and key not in document]
    if missing:
        raise SpecError(f'missing {", ".join(missing)}')
    name = document['name']
    if not isinstance(name, str) or not name.strip():
        raise SpecError(f'name must be a non-empty string, got {shown(name)}')
    runs, seed = document['runs'], document.get('seed', 0)
    if isinstance(runs, bool) or not isinstance(runs, int) or not 1 <= runs <= MAX_RUNS:
        raise SpecError(f'runs must be an integer 1 to {MAX_RUNS}, got {shown(runs)}')
    if isinstance(seed, bool) or not isinstance(seed, int) or not 0 <= seed < 2 ** 63:
        raise SpecError(f'seed must be an integer 0 to 2^63 - 1, got {shown(seed)}')
    set_name = document.get('parameter_set', 'gavrilets')
    try:
        params = load_params(set_name, allowed_dirs=list(allowed_dirs))
        digests = tuple(digest for _, digest in fingerprint(set_name, list(allowed_dirs)))
    except (ValueError, TypeError, OSError) as err:
        raise SpecError(f'parameter_set: {err}') from err
    uncertain = document['uncertain']
    if not isinstance(uncertain, dict) or not uncertain:
        raise SpecError('uncertain must map at least one parameter to its distribution')
    flight = flight_spec(document)
    distributions = tuple(_uncertain(key, entry, params, flight)
                          for key, entry in uncertain.items())
    return CampaignSpec(name.strip(), set_name, runs, seed, distributions, flight,
                        _requirements(document.get('requirements')), params, document, digests)


def _uncertain(key, entry, params: HeliParams, flight: FlightSpec) -> Distribution:
    """The checked distribution of one uncertain quantity."""
    if key in EXTRA_UNCERTAIN:
        low, high, low_open, _ = EXTRA_UNCERTAIN[key]
        if key.startswith('servo_') and flight.flight.servos is None:
            raise SpecError(f'uncertain.{key}: the servos are off (actuators.servo_dynamics)')
        nominal = _extra_nominal(key, flight)
    elif key in PARAMETER_NAMES:
        low, high, low_open = (0.0, math.inf, True) if key in POSITIVE else (-math.inf, math.inf,
                                                                             False)
        nominal = float(getattr(params, key))
    else:
        raise SpecError(f'uncertain: unknown parameter {shown(key)} of set {params.name!r} '
                        f'(nor one of {", ".join(EXTRA_UNCERTAIN)})')
    dist = _distribution(key, entry, nominal)
    if key in POSITIVE and not dist.low > 0.0:
        raise SpecError(f'uncertain.{key}: {key} must stay > 0, but this {dist.kind} '
                        f'can reach {dist.low:g}: bound it below (bounds: [low, high])')
    if dist.low < low or (low_open and dist.low == low) or dist.high > high:
        raise SpecError(f'uncertain.{key}: {key} must stay within {"(" if low_open else "["}'
                        f'{low:g}, {high:g}], but this {dist.kind} spans {dist.low:g} to '
                        f'{dist.high:g}: bound it (bounds: [low, high])')
    return dist


def _extra_nominal(key: str, flight: FlightSpec) -> float:
    """The value an extra uncertain quantity has without its draw (the normal's default mean)."""
    f = flight.flight
    if key.startswith('servo_'):
        return float(getattr(f.servos, SERVO_FIELDS[key]))
    return {'wind_speed': f.wind.speed, 'wind_from_deg': math.degrees(f.wind.from_direction),
            'turbulence_sigma': f.sigma_w, 'cg_down': 0.0}[key]


def _requirements(section) -> tuple:
    """The checked ``requirements``: metric -> {min, max}."""
    section = mapping('requirements', section, tuple(METRICS))
    out = []
    for metric, bounds in section.items():
        bounds = mapping(f'requirements.{metric}', bounds, ('min', 'max'))
        if not bounds:
            raise SpecError(f'requirements.{metric} needs min or max')
        low = number(f'requirements.{metric}.min', bounds.get('min', -math.inf), finite=False)
        high = number(f'requirements.{metric}.max', bounds.get('max', math.inf), finite=False)
        if not low <= high:
            raise SpecError(f'requirements.{metric}: min must not exceed max')
        out.append(Requirement(metric, low, high))
    return tuple(out)


def load(path) -> CampaignSpec:
    """Read and check the spec file at ``path`` (a regular file of at most MAX_SPEC_BYTES,
    read as :mod:`heli_dynamics.strict_yaml` reads: no aliases, duplicate keys or deep
    nesting); a parameter set given as a file must sit in the spec's folder."""
    path = Path(path)
    try:
        document = strict_yaml.parse(strict_yaml.read_limited(path, MAX_SPEC_BYTES))
    except OSError as err:
        raise SpecError(f'cannot read the spec {path.name}: {err.strerror}') from err
    except strict_yaml.StrictYAMLError as err:
        raise SpecError(f'the spec {path.name}: {err}') from err
    return parse(document, [path.parent])
