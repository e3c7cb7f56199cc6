"""Install heli_linearizer: linear models, modes, the trim/linearize services and modal report."""
from setuptools import find_packages, setup

PACKAGE = 'heli_linearizer'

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
    description='Linear models and modes of the X-Cell 60; trim/linearize services, modal report.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'linearizer = heli_linearizer.ros.linearizer_node:main',
            'modal_report = heli_linearizer.ros.modal_report_node:main',
        ],
    },
)
