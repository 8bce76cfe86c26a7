"""ament_python package: the PID baseline controller."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = "sixton_baseline"

setup(
    name=PACKAGE,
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
    description="Cascaded-PID baseline (the paper A3R baseline).",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "pid_node = sixton_baseline.pid_node:main",
        ],
    },
)
