"""ament_python package: the orchestrator (scenarios, campaigns, the process and in-process runners, the CLI)."""
from glob import glob

from setuptools import find_packages, setup

PACKAGE = "sixton_orchestration"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/scenarios", glob("scenarios/*.yaml")),
        (f"share/{PACKAGE}/campaigns", glob("campaigns/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="Sixton flight stack team",
    maintainer_email="flightstack@sixton-robotics.org",
    description="The Sixton orchestrator: scenarios, campaigns, runners and the command line.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["sixton_orchestrator = sixton_orchestration.cli:entry_point"]},
)
