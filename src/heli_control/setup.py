"""Install heli_control: the LQR hover/speed hold client and the setpoint pattern."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = 'heli_control'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/launch', glob('launch/*.launch.py')),
        ('share/' + PACKAGE + '/policies', glob('policies/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='heli suite team',
    maintainer_email='heli@example.com',
    description='LQR hover and speed hold from the linearizer service; setpoint pattern; '
                'learned policies flown in numpy.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'hover_hold = heli_control.ros.hover_hold_node:main',
            'pattern = heli_control.ros.pattern_node:main',
            'policy = heli_control.ros.policy_node:main',
        ],
    },
)
