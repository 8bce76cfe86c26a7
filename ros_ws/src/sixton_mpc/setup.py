"""ament_python package: the paper's linear MPC (solved with sixton_gpad), its generated C step's
hand-written sources, and the MPC node."""
import os
from glob import glob

from setuptools import find_packages, setup
from setuptools.command.build_py import build_py

PACKAGE = "sixton_mpc"
# colcon --symlink-install runs setup.py from the build dir: anchor sources on this file.
HERE = os.path.dirname(os.path.realpath(__file__))

# the generated MPC step's own C sources (sixton_mpc/codegen.py copies them beside its data and
# GPAD's core, which sixton_gpad installs)
STEP_C_SOURCES = [os.path.join(HERE, "step", name) for name in
                  ("sixton_mpc_step.c", "sixton_mpc_step.h", "step_replay.c")]


class BuildPyWithStepSources(build_py):
    """build_py that also installs the step's C sources as sixton_mpc/csrc (package data)."""

    def run(self):
        super().run()
        target = os.path.join(self.build_lib, PACKAGE, "csrc")
        os.makedirs(target, exist_ok=True)
        for source in STEP_C_SOURCES:
            self.copy_file(source, os.path.join(target, os.path.basename(source)))


setup(
    name=PACKAGE,
    cmdclass={"build_py": BuildPyWithStepSources},
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="Sixton flight stack team",
    maintainer_email="flightstack@sixton-robotics.org",
    description="Linear MPC of the paper solved with GPAD (sixton_gpad), and the MPC node.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "mpc_node = sixton_mpc.mpc_node:main",
        ],
    },
)
