from setuptools import find_packages, setup

package_name = 'epuck_sim_node'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={'epuck_sim_node': ['worlds/*.yml']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/epuck_sim_node']),
        ('share/epuck_sim_node', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description='A pymunk e-puck simulator that stands in for Webots: sensor_msgs/Range per IR sensor, a camera sensor_msgs/Image, /clock, odometry; drives on cmd_vel.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'epuck_sim_node = epuck_sim_node.__main__:main',
        ],
    },
)
