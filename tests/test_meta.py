"""Cheap meta-tests: lint clean, public functions documented, components free of rclpy."""
import ast
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "fflight_ros"


def test_ruff_clean():
    ruff = Path(sys.executable).parent / "ruff"
    res = subprocess.run([str(ruff), "check", str(PKG), str(ROOT / "tests")], capture_output=True, text=True,
                         cwd=ROOT)
    assert res.returncode == 0, res.stdout + res.stderr


def test_public_functions_documented():
    missing = []
    for path in PKG.rglob("*.py"):
        tree = ast.parse(path.read_text())
        if ast.get_docstring(tree) is None:
            missing.append(str(path))
        for node in tree.body:
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and not node.name.startswith("_"):
                if ast.get_docstring(node) is None:
                    missing.append(f"{path.name}:{node.name}")
    assert not missing, missing


def test_components_never_import_rclpy():
    for sub in ("models", "control", "sim"):
        for path in (PKG / sub).rglob("*.py"):
            text = path.read_text()
            assert "import rclpy" not in text and "from rclpy" not in text, path


def _calls(tree, names) -> bool:
    return any(isinstance(n, ast.Call) and getattr(n.func, "attr", getattr(n.func, "id", "")) in names
               for n in ast.walk(tree))


def test_messages_are_read_by_field_name():
    """Nodes and the simulation read messages by field name (MessageType.unpack_fields, topics.decode):
    outside the codec (sim/messages.py) nothing in nodes/ or sim/ calls the positional ``unpack``,
    indexes what a read returns by position, or, where it reads a message, spreads a slice of values
    into an object."""
    readers = {"unpack_fields", "decode", "decode_event"}
    found = []
    for path in [*(PKG / "nodes").glob("*.py"), *(PKG / "sim").glob("*.py")]:
        if path.name == "messages.py":
            continue
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            where = f"{path.relative_to(ROOT)}:{getattr(node, 'lineno', 0)}"
            if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "unpack":
                found.append(f"{where} unpack()")
            if (isinstance(node, ast.Subscript) and isinstance(node.value, ast.Call)
                    and getattr(node.value.func, "attr", getattr(node.value.func, "id", "")) in readers
                    and isinstance(node.slice, ast.Constant)):
                found.append(f"{where} a read indexed by position")
            if isinstance(node, ast.FunctionDef) and _calls(node, readers | {"unpack"}):
                found += [f"{path.relative_to(ROOT)}:{n.lineno} a slice of read values spread"
                          for n in ast.walk(node) if isinstance(n, ast.Starred)
                          and isinstance(n.value, ast.Subscript) and isinstance(n.value.slice, ast.Slice)]
    assert not found, found


#: each third-party import of fflight_ros -> its rosdep key in package.xml (a ROS package is its own key;
#: PyPI-only packages take rosdep's "-pip" keys)
ROSDEP_KEYS = {"numpy": "python3-numpy", "scipy": "python3-scipy", "control": "python3-control",
               "numba": "python3-numba", "yaml": "python3-yaml", "matplotlib": "python3-matplotlib",
               "tqdm": "python3-tqdm", "dask": "python3-dask", "zstandard": "python3-zstandard",
               "mcap": "python3-mcap-pip", "rosbags": "python3-rosbags-pip", "foxglove": "python3-foxglove-sdk-pip"}


def test_package_xml_lists_every_dependency():
    """rosdep can install the package: every module fflight_ros imports from outside the standard library,
    and every message package its topics use (nodes/base.msg_class imports them by name), is an
    exec_depend of package.xml."""
    import xml.etree.ElementTree as ET

    from fflight_ros.nodes.graph import RECORDED_TOPICS
    from fflight_ros.sim.messages import PACKAGE
    from fflight_ros.sim.topics import CLOCK_TOPIC, EVENTS_TOPIC, ROSOUT_TOPIC, topic_type
    imported = set()
    for path in PKG.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                imported |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                imported.add(node.module.split(".")[0])
    third_party = imported - set(sys.stdlib_module_names) - {"fflight_ros"}
    messages = {t.split("/")[0] if "/" in t else PACKAGE
                for t in map(topic_type, (*RECORDED_TOPICS, CLOCK_TOPIC, EVENTS_TOPIC, ROSOUT_TOPIC))}
    depends = {e.text for e in ET.parse(ROOT / "package.xml").getroot() if e.tag == "exec_depend"}
    wanted = {ROSDEP_KEYS.get(m, m) for m in third_party | messages | {"builtin_interfaces"}}
    assert wanted <= depends, sorted(wanted - depends)


def _module_imports() -> dict[str, set[str]]:
    """fflight_ros module -> the fflight_ros modules it imports anywhere in its file (function-level
    imports too: a lazy import still ties the two modules together)."""
    files = {}
    for path in PKG.rglob("*.py"):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        files[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    graph = {}
    for name, path in files.items():
        package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
        deps = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = ".".join((package[:len(package) - node.level + 1] if node.level else [])
                                + ([node.module] if node.module else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in files else base for a in node.names]
            else:
                continue
            for target in targets:
                while target and target not in files:
                    target = target.rpartition(".")[0]
                if target and target != name:
                    deps.add(target)
        graph[name] = deps
    return graph


def test_no_import_circle():
    """No fflight_ros module reaches itself through its imports (docs/architecture.md: the layers)."""
    graph = _module_imports()
    assert "fflight_ros.sim.components" in graph["fflight_ros.sim.runner"]      # the walk sees imports
    circles = []
    for start in graph:
        stack, seen = [(start, (start,))], set()
        while stack:
            node, path = stack.pop()
            for dep in graph[node]:
                if dep == start:
                    circles.append(" -> ".join((*path, start)))
                elif dep not in seen:
                    seen.add(dep)
                    stack.append((dep, (*path, dep)))
    assert not circles, circles[:3]
