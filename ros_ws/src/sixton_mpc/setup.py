"""ament_python package: the paper's linear MPC, GPAD in C (two precisions), and the MPC node."""
import os
from glob import glob

import numpy
from setuptools import Extension, find_packages, setup
from setuptools.command.build_py import build_py

PACKAGE = "sixton_mpc"
# colcon --symlink-install runs setup.py from the build dir: anchor sources on this file.
HERE = os.path.dirname(os.path.realpath(__file__))
GPAD = os.path.join(HERE, "gpad")
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-O3"]


def gpad_extension(precision: str) -> Extension:
    """The GPAD binding built from one source for `precision` ("double" or "float")."""
    return Extension(
        f"{PACKAGE}._gpad_{precision}",
        sources=[os.path.join(GPAD, "src", "gpad.c"), os.path.join(GPAD, "python", "gpadmodule.c")],
        include_dirs=[os.path.join(GPAD, "include"), numpy.get_include()],
        # a header change (gpad_config.h's constants) rebuilds the binding
        depends=[os.path.join(GPAD, "include", h) for h in ("gpad.h", "gpad_config.h")],
        define_macros=[("GPAD_FLOAT", "1")] if precision == "float" else [],
        extra_compile_args=STRICT,
    )


# the generated MPC step's C sources (sixton_mpc/codegen.py copies them beside its data)
STEP_C_SOURCES = [os.path.join(GPAD, *p) for p in (
    ("src", "gpad.c"), ("include", "gpad.h"), ("include", "gpad_config.h"),
    ("step", "sixton_mpc_step.c"), ("step", "sixton_mpc_step.h"), ("step", "step_replay.c"))]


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
    ext_modules=[gpad_extension("double"), gpad_extension("float")],
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="Sixton flight stack team",
    maintainer_email="flightstack@sixton-robotics.org",
    description="Linear MPC of the paper solved with GPAD in C.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "mpc_node = sixton_mpc.mpc_node:main",
        ],
    },
)
