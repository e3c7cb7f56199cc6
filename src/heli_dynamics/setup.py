"""Install heli_dynamics: the X-Cell 60 model, trim, simulator, the sim node and config/."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'heli_dynamics'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={PACKAGE: ['params/*.yaml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/config', glob('config/*.yaml')),
        ('share/' + PACKAGE + '/launch', glob('launch/*.launch.py')),
        ('share/' + PACKAGE + '/rviz', glob('rviz/*.rviz')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='heli suite team',
    maintainer_email='heli@example.com',
    description='Nonlinear X-Cell 60 helicopter model, trim and simulator node.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'sim = heli_dynamics.ros.sim_node:main',
        ],
    },
)
