"""A recording's place on disk: a lone MCAP file, or a rosbag2 bag folder as `ros2 bag record -s mcap` makes.

A bag folder NAME/ holds NAME_0.mcap and metadata.yaml, whose one key ``rosbag2_bagfile_information``
maps to the BagMetadata (rosbag2_storage/src/rosbag2_storage/metadata_io.cpp, ``write_metadata`` and
``read_metadata``; its fields as rosbag2_storage/include/rosbag2_storage/yaml.hpp's
``convert<BagMetadata>::decode`` reads them), the file names relative to the folder. A path that
ends in ``.mcap`` names a file; any other names a folder.
"""
from __future__ import annotations

import os
from pathlib import Path

import yaml

from ..config import FflightError

__all__ = ["METADATA_FILE", "is_folder", "bag_file", "mcap_file", "write_metadata"]

METADATA_FILE = "metadata.yaml"
_SUFFIX = ".mcap"


def is_folder(path: Path) -> bool:
    """A path to write names a bag folder unless it ends in .mcap."""
    return Path(path).suffix != _SUFFIX


def bag_file(folder: Path) -> Path:
    """The MCAP file a bag folder's recording goes to: NAME/NAME_0.mcap (rosbag2's first split)."""
    folder = Path(folder)
    return folder / f"{folder.name}_0{_SUFFIX}"


def mcap_file(path) -> Path:
    """The MCAP file of a recording ``path``: the file itself, or a bag folder's (the first of its
    metadata.yaml's ``relative_file_paths``; without a metadata.yaml, its one .mcap file)."""
    path = Path(path)
    if not path.is_dir():
        return path
    meta = path / METADATA_FILE
    if meta.is_file():
        try:
            info = yaml.safe_load(meta.read_text())["rosbag2_bagfile_information"]
            return path / info["relative_file_paths"][0]
        except (yaml.YAMLError, OSError, TypeError, KeyError, IndexError) as exc:
            raise FflightError(f"{meta}: not a rosbag2 metadata file ({exc.__class__.__name__}: {exc})") from None
    files = sorted(path.glob(f"*{_SUFFIX}"))
    if len(files) != 1:
        raise FflightError(f"{path}: a bag folder without {METADATA_FILE} must hold one .mcap file, "
                           f"found {len(files)}")
    return files[0]


def write_metadata(folder: Path, info: dict) -> None:
    """Write the BagMetadata map ``info`` as the folder's metadata.yaml, whole or not at all."""
    target = Path(folder) / METADATA_FILE
    part = target.with_name(f".{METADATA_FILE}.part")
    part.write_text(yaml.safe_dump({"rosbag2_bagfile_information": info}, sort_keys=False))
    os.replace(part, target)
