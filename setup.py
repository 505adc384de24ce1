"""The wheel's build step: the checkout's built-in scenarios, trees and experiment tables
become package data (``mdrlbt/_data/``, read by ``mdrlbt.package_data``), so a
non-editable install works outside the checkout. The folders stay where they are; an
editable install reads them there. Everything else is in ``pyproject.toml``."""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

HERE = Path(__file__).resolve().parent
FOLDERS = {
    "scenarios": ("*.xml", "*.yaml"),
    "trees": ("*.xml", "*.yaml"),
    "experiments": ("*.yaml",),
}
"""The folders a wheel carries (``mdrlbt.package_data.FOLDERS``) and the files taken."""


class BuildWithData(build_py):
    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return  # an editable install reads the checkout's folders
        for name, patterns in FOLDERS.items():
            source = HERE / name
            target = Path(self.build_lib) / "mdrlbt" / "_data" / name
            for pattern in patterns:
                for path in sorted(source.rglob(pattern)):
                    copy = target / path.relative_to(source)
                    copy.parent.mkdir(parents=True, exist_ok=True)
                    shutil.copyfile(path, copy)


setup(cmdclass={"build_py": BuildWithData})
