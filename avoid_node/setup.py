from setuptools import find_packages, setup

package_name = 'avoid_node'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/avoid_node']),
        ('share/avoid_node', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description="Layer 1 of the report's controller: obstacle avoidance from six IR ranges, a wheel-speed suggestion on avoid/wheels.",
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'avoid_node = avoid_node.__main__:main',
        ],
    },
)
