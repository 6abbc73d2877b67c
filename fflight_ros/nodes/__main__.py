"""``python -m fflight_ros.nodes NODE [--ros-args ...]``: run one node (what `ros2 run fflight_ros NODE` runs)."""
from __future__ import annotations

import sys

from .base import end_process
from .launch import node_main

if __name__ == "__main__":
    end_process(node_main(sys.argv[1:]))
