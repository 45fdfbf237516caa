from setuptools import find_packages, setup

package_name = 'arbiter_node'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/arbiter_node']),
        ('share/arbiter_node', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description="Fuses the layers' suggestions with the report's rule (wheel = A + 0.1 S + 0.01) into cmd_vel, with a stop watchdog.",
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'arbiter_node = arbiter_node.__main__:main',
        ],
    },
)
