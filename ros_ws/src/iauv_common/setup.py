"""Package set-up of iauv_common (ament_python, as ros2/examples minimal_publisher).

Besides the Python package it builds iauv_common.ros._serialized_recording, the recorder's data path
in C++ on rcl, with pybind11, against the rcl, rmw and rcutils headers and libraries that the ROS 2
wheels install into the virtualenv's include/ and lib/.
"""

import importlib.util
from glob import glob
from pathlib import Path

from pybind11.setup_helpers import Pybind11Extension, build_ext
from setuptools import find_packages, setup

package_name = "iauv_common"
# The virtualenv that holds rclpy (<prefix>/lib/python3.X/site-packages/rclpy); not sys.prefix, which
# colcon points at the install base.
ros_prefix = Path(importlib.util.find_spec("rclpy").origin).resolve().parents[4]

serialized_recording = Pybind11Extension(
    "iauv_common.ros._serialized_recording",
    ["src/serialized_recording.cpp"],
    # Each ROS package's headers are in include/<package>/<package>/.
    include_dirs=sorted(
        str(d) for d in (ros_prefix / "include").iterdir() if d.is_dir() and not d.name.startswith("python")
    ),
    library_dirs=[str(ros_prefix / "lib")],
    libraries=["rcl", "rmw", "rcutils"],
    runtime_library_dirs=[str(ros_prefix / "lib")],
    extra_compile_args=["-O3"],
    cxx_std=17,
)

setup(
    name=package_name,
    version="0.2.0",
    packages=find_packages(exclude=["test"]),
    ext_modules=[serialized_recording],
    cmdclass={"build_ext": build_ext},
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
