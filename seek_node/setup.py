from setuptools import find_packages, setup

package_name = 'seek_node'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/seek_node']),
        ('share/seek_node', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description="Layer 2 of the report's controller: steering toward a block of a chosen colour from the camera image, a wheel-speed suggestion on seek/wheels.",
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'seek_node = seek_node.__main__:main',
        ],
    },
)
