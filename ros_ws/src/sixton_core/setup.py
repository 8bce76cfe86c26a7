"""ament_python package: what every Sixton package shares."""
from setuptools import find_packages, setup

PACKAGE = "sixton_core"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="Sixton flight stack team",
    maintainer_email="flightstack@sixton-robotics.org",
    description="What every Sixton node shares: reference shaping, topics, the node main and spinner.",
    license="Apache-2.0",
)
