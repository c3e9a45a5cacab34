"""Package set-up of iauv_common (ament_python, as ros2/examples minimal_publisher)."""

from glob import glob

from setuptools import find_packages, setup

package_name = "iauv_common"

setup(
    name=package_name,
    version="0.2.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="I-AUV stack maintainers",
    maintainer_email="maintainers@iauv-stack.org",
    description="What every package of the I-AUV stack shares: contract names, geometry, configuration, ROS plumbing.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "container = iauv_common.ros.container:main",
        ],
    },
)
