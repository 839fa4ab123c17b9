"""The terrain components database: folders of rock meshes and reliefs that scenarios name.

A scenario refers to a component by its path relative to a components folder
(``"rocks/rock_01.stl"``), optionally without suffix (``"rocks/rock_01"``) or, when
the file name is unique, by its bare stem (``"rock_01"``). Folders are searched in
order and the first folder holding a match wins, so user folders listed before the
shipped one override it. Resolution never leaves the folders: ``..`` components
are refused and so are symlinks whose target lies outside the folder.

Kinds follow the file type: ``.npz``/``.npy``/``.png``/``.csv`` are reliefs,
``.stl``/``.obj`` are meshes, and meshes inside a ``rocks`` sub-folder are rocks.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

import trimesh

from rot_ros.errors import ConfigError
from rot_ros.paths import share_folder
from rot_ros.terrain.obstacles import MESH_SUFFIXES, load_mesh
from rot_ros.terrain.relief import Relief
from rot_ros.terrain.relief_io import RELIEF_SUFFIXES, relief_from_file

COMPONENTS_PATH_ENV = "ROT_COMPONENTS_PATH"
COMPONENT_SUFFIXES: tuple[str, ...] = RELIEF_SUFFIXES + MESH_SUFFIXES
ROCKS_FOLDER = "rocks"
COMPONENTS_SUBFOLDER = "scenarios/components"


@dataclass(frozen=True)
class Component:
    """One file of the database.

    Attributes:
        name: Path relative to its components folder, ``/``-separated.
        kind: ``"rock"``, ``"mesh"`` or ``"relief"``.
        path: Absolute, symlink-free path of the file.
        folder: The components folder holding it.
    """

    name: str
    kind: str
    path: Path
    folder: Path


def component_kind(name: str) -> str:
    """Kind of a component from its relative name: ``"rock"``, ``"mesh"`` or ``"relief"``.

    Args:
        name: Relative path with a component suffix.

    Returns:
        The kind.

    Raises:
        ConfigError: The suffix is not a component type.
    """
    relative = PurePosixPath(name)
    suffix = relative.suffix.lower()
    if suffix in RELIEF_SUFFIXES:
        return "relief"
    if suffix in MESH_SUFFIXES:
        return "rock" if ROCKS_FOLDER in relative.parts[:-1] else "mesh"
    raise ConfigError(
        f"component {name!r} has unsupported type {suffix or '(none)'!r}; "
        f"allowed: {', '.join(COMPONENT_SUFFIXES)}"
    )


def shipped_components_folder() -> Path | None:
    """The components folder shipped with rot_ros, or None when it cannot be found.

    Looked up in order: ``<repo>/scenarios/components`` next to the package sources
    (source or editable checkout), the ament index share directory of ``rot_ros``,
    then ``<sys.prefix>/share/rot_ros/scenarios/components`` (pip install).

    Returns:
        The existing folder, or None.
    """
    return share_folder(COMPONENTS_SUBFOLDER)


def user_components_folders() -> list[Path]:
    """Folders listed in ``$ROT_COMPONENTS_PATH`` (``os.pathsep``-separated), in order.

    Returns:
        The folders; empty entries are skipped.

    Raises:
        ConfigError: An entry is not an existing directory.
    """
    folders = []
    for entry in os.environ.get(COMPONENTS_PATH_ENV, "").split(os.pathsep):
        if not entry.strip():
            continue
        folder = Path(entry).expanduser()
        if not folder.is_dir():
            raise ConfigError(f"{COMPONENTS_PATH_ENV} entry {entry!r} is not a directory")
        folders.append(folder)
    return folders


def default_components_folders() -> list[Path]:
    """The user folders of ``$ROT_COMPONENTS_PATH`` followed by the shipped folder.

    Returns:
        Existing folders, first searched first.
    """
    shipped = shipped_components_folder()
    return user_components_folders() + ([shipped] if shipped is not None else [])


def _is_within(path: Path, folder: Path) -> bool:
    return path == folder or folder in path.parents


class ComponentsDB:
    """Resolve and list the terrain components of a list of folders.

    Args:
        folders: Components folders, searched in order.

    Raises:
        ConfigError: A folder is not an existing directory.
    """

    def __init__(self, folders: Sequence[str | os.PathLike]) -> None:
        self.folders: list[Path] = []
        for folder in folders:
            folder = Path(folder).expanduser()
            if not folder.is_dir():
                raise ConfigError(f"components folder {str(folder)!r} is not a directory")
            self.folders.append(folder.resolve())

    @classmethod
    def default(cls) -> ComponentsDB:
        """The database over :func:`default_components_folders`."""
        return cls(default_components_folders())

    def _searched(self) -> str:
        return ", ".join(str(f) for f in self.folders) or "(no components folders)"

    def _files(self, folder: Path) -> list[tuple[str, Path]]:
        """``(name, path)`` of every component file under ``folder``, sorted by name.

        Symlinked directories are not descended into; symlinked files are listed only
        when their target stays inside the folder.
        """
        found = []
        for directory, subdirs, files in os.walk(folder):
            subdirs.sort()
            for file_name in files:
                if Path(file_name).suffix.lower() not in COMPONENT_SUFFIXES:
                    continue
                path = Path(directory, file_name)
                target = path.resolve()
                if target.is_file() and _is_within(target, folder):
                    found.append((path.relative_to(folder).as_posix(), target))
        return sorted(found)

    def resolve(self, name: str | os.PathLike, allow_absolute: bool = False) -> Path:
        """Find the file a scenario means by ``name``.

        Args:
            name: ``"rocks/rock_01.stl"``, ``"rocks/rock_01"`` or ``"rock_01"``; an
                absolute path only with ``allow_absolute``.
            allow_absolute: Accept an absolute path to a file anywhere (trusted input).

        Returns:
            The absolute, symlink-free path of an existing component file.

        Raises:
            ConfigError: The name is empty, absolute (not allowed), contains ``..``,
                matches nothing or several files, or leads outside the folders.
        """
        if not isinstance(name, str | os.PathLike):
            raise ConfigError(f"component name must be a path, got {name!r}")
        text = os.fspath(name)
        if not text.strip() or "\0" in text:
            raise ConfigError(f"component name must be a non-empty path, got {name!r}")
        if Path(text).is_absolute():
            if not allow_absolute:
                raise ConfigError(
                    f"component {text!r}: absolute paths are not allowed here; name it "
                    f"relative to the components folders ({self._searched()})"
                )
            path = Path(text).resolve()
            component_kind(path.name)
            if not path.is_file():
                raise ConfigError(f"component file {text!r} does not exist")
            return path
        relative = PurePosixPath(text)
        if ".." in relative.parts:
            raise ConfigError(
                f"component {text!r}: '..' is not allowed; components must stay inside "
                f"the components folders ({self._searched()})"
            )
        has_suffix = relative.suffix.lower() in COMPONENT_SUFFIXES
        wanted = relative.as_posix()
        for folder in self.folders:
            direct = folder.joinpath(*relative.parts)
            if has_suffix and direct.is_file():
                target = direct.resolve()
                if not _is_within(target, folder):
                    raise ConfigError(
                        f"component {text!r} is a link to {str(target)!r}, outside its "
                        f"components folder {str(folder)!r}"
                    )
                return target
            matches = [
                (candidate, path)
                for candidate, path in self._files(folder)
                if _matches(candidate, wanted, has_suffix)
            ]
            if len(matches) > 1:
                names = ", ".join(candidate for candidate, _ in matches)
                raise ConfigError(
                    f"component {text!r} is ambiguous in {str(folder)!r}: {names}; "
                    "give the sub-folder and suffix"
                )
            if matches:
                return matches[0][1]
        raise ConfigError(
            f"component {text!r} not found in components folders {self._searched()} "
            f"(component types: {', '.join(COMPONENT_SUFFIXES)})"
        )

    def list(self) -> list[Component]:
        """Every component of every folder, folder by folder, sorted by name.

        Returns:
            The components; a name shadowed by an earlier folder is listed again.
        """
        return [
            Component(name=name, kind=component_kind(name), path=path, folder=folder)
            for folder in self.folders
            for name, path in self._files(folder)
        ]

    def load_relief(
        self,
        name: str,
        cell: float | None = None,
        z_scale: float = 1.0,
        origin: tuple[float, float] | None = None,
    ) -> Relief:
        """Resolve ``name`` and read it with :func:`relief_from_file`."""
        path = self.resolve(name)
        if component_kind(path.name) != "relief":
            raise ConfigError(f"component {name!r} is a mesh, not a relief")
        return relief_from_file(path, cell=cell, z_scale=z_scale, origin=origin)

    def load_mesh(self, name: str) -> trimesh.Trimesh:
        """Resolve ``name`` and read it with :func:`load_mesh`."""
        path = self.resolve(name)
        if component_kind(path.name) == "relief":
            raise ConfigError(f"component {name!r} is a relief, not a mesh")
        return load_mesh(path)


def _matches(candidate: str, wanted: str, has_suffix: bool) -> bool:
    """Whether a file's relative name answers a requested name (see :class:`ComponentsDB`)."""
    path = PurePosixPath(candidate)
    if has_suffix:
        # Only a bare file name (no folder) is searched for in sub-folders.
        return "/" not in wanted and path.name == wanted
    without_suffix = path.with_suffix("").as_posix()
    return without_suffix == wanted or ("/" not in wanted and path.stem == wanted)
