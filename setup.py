"""The one installed package ``smc68k``, made of the repository's top-level folders.

The folders stay where the design put them (``firmware/``, ``emulator/``, ``hostsim/``,
``tools/``); setuptools' package-dir mapping installs them as ``smc68k.firmware``,
``smc68k.emulator``, ``smc68k.hostsim`` and ``smc68k.tools``, so nothing of this project
lands in site-packages under a name another project could use.  Everything else is in
pyproject.toml.
"""
from setuptools import find_packages, setup

PARTS = ("firmware", "emulator", "hostsim", "tools")

setup(
    packages=["smc68k"] + [f"smc68k.{p}" for p in find_packages(include=[f"{part}*"
                                                                         for part in PARTS])],
    package_dir={"smc68k": "smc68k", **{f"smc68k.{part}": part for part in PARTS}},
)
