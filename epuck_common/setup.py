from setuptools import find_packages, setup

package_name = 'epuck_common'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/epuck_common']),
        ('share/epuck_common', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description="What every epuck-ann package shares: the e-puck's numbers, topic names, frame ids, QoS, the stamp join, messages kept serialized, the nodes' main() and executor.",
    license='Apache-2.0',
)
