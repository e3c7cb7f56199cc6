"""The installed parameters file gives the estimator the sim's own site (issue 40): the
filter places the fixes and takes the field and the air at the origin, date and field
elevation it is given, so each key it shares with the sim must hold the sim's value, and
its magnetometer rate and publish rate the sim's mag_rate and hover_hold's odom_rate."""
import yaml

from conftest import ROOT

SHARED = ('parameter_set', 'origin_latitude_deg', 'origin_longitude_deg', 'geoid_height',
          'magnetic_date', 'mag_rate')


def test_the_estimator_is_given_the_sims_site_and_rates():
    config = yaml.safe_load((ROOT / 'src' / 'heli_dynamics' / 'config' / 'sim.yaml').read_text())
    sim = config['/**/sim']['ros__parameters']
    estimator = config['/**/estimator']['ros__parameters']
    for key in SHARED:
        assert estimator[key] == sim[key], key
    assert estimator['publish_rate'] == config['/**/hover_hold']['ros__parameters']['odom_rate']
