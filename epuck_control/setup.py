from setuptools import find_packages, setup

package_name = 'epuck_control'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/epuck_control']),
        ('share/epuck_control', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description="The e-puck controller's logic without ROS: IR and colour preprocessing, the avoidance, seek and wander layers, the caution's sweep, the arbiter with its fusion and reflex, and the networks they load.",
    license='Apache-2.0',
)
