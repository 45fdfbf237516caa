from setuptools import find_packages, setup

package_name = 'safeio'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/safeio']),
        ('share/safeio', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description='Safe file handling for every epuck-ann package: YAML with line numbers (yaml.safe_load only), typed field readers, the one bad-input error, atomic writes. No ROS.',
    license='Apache-2.0',
)
