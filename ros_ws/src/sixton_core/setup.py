"""ament_python package: what every Sixton package shares (the vehicle model, the reference shaper node)."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = "sixton_core"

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
    description="What every Sixton node shares: the vehicle model, reference shaping and its node, topics, "
                "the node main and spinner.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "reference_shaper = sixton_core.shaper_node:main",
        ],
    },
)
