"""MkDocs hooks of the documentation site (mkdocs.yml names this file).

- The API reference is read from the source by mkdocstrings (griffe), which finds a
  package by its folder; ours is the repository's top-level folders mapped to
  ``smc68k.*`` by setup.py, so the build first lays out that mapping as a tree of links
  under ``build/docs-package/smc68k`` (the path mkdocs.yml gives the handler).
- The reference pages are generated at each build, so they cannot go stale:
  ``reference/cli.md`` from the command line's parsers (:mod:`tools.docs.reference`),
  ``reference/api.md`` with one mkdocstrings block per public module.
"""
from __future__ import annotations

import shutil
from pathlib import Path

from mkdocs.structure.files import File

__all__ = ["PARTS", "ROOT", "TREE", "package_tree", "on_config", "on_files"]

#: The top-level folders that are ``smc68k``'s subpackages (as setup.py maps them).
PARTS = ("firmware", "emulator", "hostsim", "tools")


def package_tree(root: Path, where: Path) -> Path:
    """``where/smc68k``: links to the package face's files and to each part's folder."""
    pkg = where / "smc68k"
    if pkg.exists():
        shutil.rmtree(pkg)
    pkg.mkdir(parents=True)
    for f in (root / "smc68k").glob("*.py"):
        (pkg / f.name).symlink_to(f.resolve())
    for part in PARTS:
        (pkg / part).symlink_to((root / part).resolve(), target_is_directory=True)
    return pkg


#: The repository (this file is its tools/docs/mkdocs_hooks.py): the package's source,
#: wherever the configuration that names the hooks is.
ROOT = Path(__file__).resolve().parents[2]


#: Where the link tree is laid out (mkdocs.yml's handler path).
TREE = ROOT / "build" / "docs-package"


def on_config(config, **kwargs):
    package_tree(ROOT, TREE)
    return config


# the handler keeps only search paths that exist when the plugins are configured, which
# may be before this hook's on_config: lay the tree out as MkDocs loads the hooks
package_tree(ROOT, TREE)


def on_files(files, config, **kwargs):
    from smc68k.tools.docs import reference
    root = ROOT
    for path, text in (("reference/cli.md", reference.cli_page()),
                       ("reference/api.md", reference.api_page(root, PARTS))):
        files.append(File.generated(config, path, content=text))
    return files
