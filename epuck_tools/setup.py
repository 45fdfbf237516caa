from setuptools import find_packages, setup

package_name = 'epuck_tools'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/epuck_tools']),
        ('share/epuck_tools', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description='Tools around a run of the e-puck system: rosbag2 reading and writing, recording, a recorded run as frames, the topic tap, the ROS graph inspection.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'record = epuck_tools.record:main',
            'graph = epuck_tools.graph:main',
        ],
    },
)
