"""Package set-up of iauv_control (ament_python, as ros2/examples minimal_publisher)."""

from glob import glob

from setuptools import find_packages, setup

package_name = "iauv_control"

setup(
    name=package_name,
    version="0.1.0",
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
    description="Vehicle, arm and gripper controllers of the I-AUV.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "vehicle_controller = iauv_control.vehicle_controller_node:main",
            "arm_controller = iauv_control.arm_controller_node:main",
            "gripper_controller = iauv_control.gripper_controller_node:main",
        ],
    },
)
