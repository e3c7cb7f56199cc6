"""Install heli_flight_test: bag recorder, bag recovery, scripted manoeuvres, flight logs."""
from setuptools import find_packages, setup

PACKAGE = 'heli_flight_test'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/foxglove', ['foxglove/heli-view.json']),
    ],
    install_requires=['setuptools'],
    entry_points={'console_scripts': ['view = heli_flight_test.ros.view_node:main']},
    zip_safe=True,
    maintainer='heli suite team',
    maintainer_email='heli@example.com',
    description='Bag recorder, bag recovery, scripted manoeuvres and flight logs.',
    license='Apache-2.0',
)
