"""Install heli_msgs_py, the Python side of the heli_msgs interfaces."""
from setuptools import find_packages, setup

PACKAGE = 'heli_msgs_py'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='heli suite team',
    maintainer_email='heli@example.com',
    description='Message <-> numpy conversions, names and frames for heli_msgs.',
    license='Apache-2.0',
)
