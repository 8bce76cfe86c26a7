"""ament_python package: GPAD, the Sixton MPC's QP solver: its C core (src/, one file per concern;
public API include/gpad.h), built from one source as two CPython extensions, _gpad_double and
_gpad_float (python/gpadmodule.c), and installed as C sources too (sixton_gpad/csrc, package
data: the generated MPC step compiles them into its bundle)."""
import os
from glob import glob

import numpy
from setuptools import Extension, find_packages, setup
from setuptools.command.build_py import build_py

PACKAGE = "sixton_gpad"
# colcon --symlink-install runs setup.py from the build dir: anchor sources on this file.
HERE = os.path.dirname(os.path.realpath(__file__))
STRICT = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-O3"]
CORE = sorted(glob(os.path.join(HERE, "src", "*.c")))             # sixton_gpad.C_SOURCES, tested
HEADERS = sorted(glob(os.path.join(HERE, "include", "*.h"))) + sorted(glob(os.path.join(HERE, "src", "*.h")))


def gpad_extension(precision: str) -> Extension:
    """The GPAD binding built from one source for `precision` ("double" or "float")."""
    return Extension(
        f"{PACKAGE}._gpad_{precision}",
        sources=[*CORE, os.path.join(HERE, "python", "gpadmodule.c")],
        include_dirs=[os.path.join(HERE, "include"), numpy.get_include()],
        depends=HEADERS,   # a header change (gpad_config.h's constants) rebuilds the binding
        define_macros=[("GPAD_FLOAT", "1")] if precision == "float" else [],
        extra_compile_args=STRICT,
    )


class BuildPyWithCoreSources(build_py):
    """build_py that also installs the core's C sources as sixton_gpad/csrc (package data)."""

    def run(self):
        super().run()
        target = os.path.join(self.build_lib, PACKAGE, "csrc")
        os.makedirs(target, exist_ok=True)
        for source in (*CORE, *HEADERS):
            self.copy_file(source, os.path.join(target, os.path.basename(source)))


setup(
    name=PACKAGE,
    cmdclass={"build_py": BuildPyWithCoreSources},
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    ext_modules=[gpad_extension("double"), gpad_extension("float")],
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="Sixton flight stack team",
    maintainer_email="flightstack@sixton-robotics.org",
    description="GPAD QP solver in C (double and float) with its Python binding.",
    license="Apache-2.0",
)
