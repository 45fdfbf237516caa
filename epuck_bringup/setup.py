from glob import glob

from setuptools import find_packages, setup

package_name = 'epuck_bringup'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/epuck_bringup']),
        ('share/epuck_bringup', ['package.xml']),
        ('share/epuck_bringup/launch', glob('launch/*')),
        ('share/epuck_bringup/config', glob('config/*')),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description='The whole e-puck system as one command: the system table, the launcher and its monitor, launch files and parameter files, the in-process runner, several hosts, replay of a recorded run through the controller nodes.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'launcher = epuck_bringup.launcher:main',
            'multihost = epuck_bringup.multihost:main',
            'replay = epuck_bringup.replay:main',
        ],
        'epuck_eval.runners': [
            'ros = epuck_bringup.inprocess:Runners',
        ],
    },
)
