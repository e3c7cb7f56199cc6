"""Install heli_linearizer: trim/linearize services, modal report and the heli CLI."""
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
    description='Trim and linearize services, modal report node and heli CLI.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'linearizer = heli_linearizer.linearizer_node:main',
            'modal_report = heli_linearizer.modal_report_node:main',
            'heli = heli_linearizer.cli:main',
        ],
    },
)
