"""ament_python package: the nonlinear Sixton simulator (its RK4 step in C)."""
import os

from setuptools import Extension, find_packages, setup

PACKAGE = "sixton_sim"
# colcon --symlink-install runs setup.py from the build dir: anchor sources on this file.
CSRC = os.path.join(os.path.dirname(os.path.realpath(__file__)), "csrc")

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    ext_modules=[Extension(f"{PACKAGE}._dynamics",
                           sources=[os.path.join(CSRC, "sixton_dynamics.c"), os.path.join(CSRC, "dynamicsmodule.c")],
                           include_dirs=[CSRC], extra_compile_args=["-std=c99", "-Wall", "-Wextra", "-Werror", "-O2"])],
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="Sixton flight stack team",
    maintainer_email="flightstack@sixton-robotics.org",
    description="Nonlinear 6-DOF simulator of the Sixton coaxial hexacopter.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "sim_node = sixton_sim.sim_node:main",
        ],
    },
)
