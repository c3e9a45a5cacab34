"""Package set-up of iauv_perception (ament_python, as ros2/examples minimal_publisher)."""

from glob import glob

from setuptools import find_packages, setup

package_name = "iauv_perception"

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
    description="POSIT pose estimation, navigation filter and grasp planning of the I-AUV.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "navigation = iauv_perception.navigation_node:main",
            "pose_estimation = iauv_perception.pose_estimation_node:main",
            "grasp_planner = iauv_perception.grasp_planner_node:main",
        ],
    },
)
