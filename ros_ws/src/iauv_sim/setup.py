"""Package set-up of iauv_sim (ament_python, as ros2/examples minimal_publisher).

Besides the Python package it builds iauv_sim.physics._core, the compiled multibody core, against the
Pinocchio C++ library and headers that the `pin` wheel ships (cmeel prefix) and the Eigen headers of
`cmeel-eigen`, with pybind11.
"""

import importlib.util
from glob import glob
from pathlib import Path

from pybind11.setup_helpers import ParallelCompile, Pybind11Extension, build_ext
from setuptools import find_packages, setup

package_name = "iauv_sim"
# The site-packages holding the cmeel prefix (not sysconfig: colcon installs with another --prefix).
cmeel_prefix = Path(importlib.util.find_spec("cmeel").origin).resolve().parents[1] / "cmeel.prefix"

# Compile definitions exported by pinocchioTargets.cmake (pinocchio_headers, pinocchio_default and
# pinocchio_parsers); the Eigen alignment must match the library, so no -march=native.
pinocchio_definitions = [
    ("BOOST_MPL_LIMIT_LIST_SIZE", "30"),
    ("BOOST_MPL_LIMIT_VECTOR_SIZE", "30"),
    ("BOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", None),
    ("BOOST_FUSION_INVOKE_MAX_ARITY", "12"),
    ("PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", None),
    ("PINOCCHIO_WITH_URDFDOM", None),
    ("PINOCCHIO_URDFDOM_HEADERS_MAJOR_VERSION", "3"),
    ("PINOCCHIO_URDFDOM_HEADERS_MINOR_VERSION", "0"),
    ("PINOCCHIO_URDFDOM_HEADERS_PATCH_VERSION", "0"),
    ("NDEBUG", None),
]

core = Pybind11Extension(
    "iauv_sim.physics._core",
    sorted(glob("src/core/*.cpp")),
    include_dirs=[
        str(cmeel_prefix / "include"),
        str(cmeel_prefix / "include" / "eigen3"),
        str(cmeel_prefix / "include" / "pinocchio" / "deprecated"),
        str(cmeel_prefix / "include" / "urdfdom_headers"),
        str(cmeel_prefix / "include" / "urdfdom"),
    ],
    library_dirs=[str(cmeel_prefix / "lib")],
    libraries=["pinocchio_default", "pinocchio_parsers"],
    runtime_library_dirs=[str(cmeel_prefix / "lib")],
    define_macros=pinocchio_definitions,
    extra_compile_args=["-O3", "-Wno-deprecated-declarations"],
    depends=sorted(glob("src/core/*.hpp")),
    cxx_std=17,
)

ParallelCompile("IAUV_BUILD_JOBS", default=2).install()

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    ext_modules=[core],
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
    description="Multibody model, sensors and simulator node of the I-AUV.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "simulator = iauv_sim.simulator_node:main",
        ],
    },
)
