"""Start every node of a run as its own process (or all in one), watch them, stop them all cleanly.

The launcher is a small ROS node itself: it listens on /fflight/events for the clock's
progress and the run's end. It owns the children: each runs in its own session (a
terminal's Ctrl-C reaches only the launcher, which stops them in order) and dies with
the launcher (PR_SET_PDEATHSIG). A child that exits before the end stops the run
within a second, naming the node; stuck children get SIGKILL after a grace period. A run
whose clock is not heard (not started, or silent, past the clock's own timeouts) is stopped
too, and the Fast DDS files of dead processes are removed before and after (nodes/shm.py).
"""
from __future__ import annotations

import ctypes
import fcntl
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from ..config import FflightError
from .clock import STALL_S, START_TIMEOUT_S
from .graph import NODES
from .params import write_params_file
from .shm import remove_dead_files

__all__ = ["node_main", "check_nodes", "check_namespace", "choose_domain", "Launch", "running_launches"]

#: after SIGINT, a child has this long [s] before SIGKILL
GRACE_S = 3.0
#: after a failure (a node died, the clock overdue, Ctrl-C), a child other than the recorder has this
#: long [s] after SIGINT: one blocked in a reliable publish towards the dead node's reader takes the
#: signal only when Fast DDS gives up waiting for that reader's acknowledgement, about 1 s later
#: (docs/faults.md); the recorder (and a composed graph, which holds it) keeps GRACE_S to finalize its file
FAILED_GRACE_S = 0.3

#: the launcher's own bound [s] beyond the clock's start and stall timeouts: the clock reports those
#: itself, so only a clock that cannot (its process stuck, its events undelivered) meets this one
WATCHDOG_MARGIN_S = 30.0
#: how long [s] the launcher waits for the clock's "started", and then between two words from it
START_BOUND_S = START_TIMEOUT_S + WATCHDOG_MARGIN_S
SILENCE_BOUND_S = STALL_S + WATCHDOG_MARGIN_S

#: ROS domain IDs a run may pick for itself (localhost-only, so any free one will do)
DOMAIN_RANGE = range(1, 101)


def node_main(argv) -> int:
    """Run the node named argv[0] ("composed": all of them) with the remaining arguments (``--ros-args ...``)."""
    from .base import main_for
    from .composed import NODE_CLASSES
    from .player import PlayerNode
    classes = {**{name: (cls,) for name, cls in NODE_CLASSES.items()}, "player": (PlayerNode,),
               "composed": tuple(NODE_CLASSES.values())}
    if not argv or argv[0] not in classes:
        print(f"fflight node: name one of {', '.join(classes)}", file=sys.stderr)
        return 2
    return main_for(*classes[argv[0]], args=[argv[0], *argv[1:]])


def check_nodes(names) -> list[str]:
    """The node names of ``--nodes`` (comma-separated), checked against the graph."""
    unknown = [n for n in names if n not in NODES] or ([] if names else [""])
    if unknown:
        raise FflightError(f"--nodes: unknown node '{unknown[0]}' (choose from {', '.join(NODES)})")
    return list(names)


def check_namespace(name: str) -> str:
    """``--namespace NAME`` as the absolute ROS namespace "/NAME" ("" for none)."""
    import re
    name = name.strip("/")
    if name and not re.fullmatch(r"[A-Za-z][A-Za-z0-9_]*(/[A-Za-z][A-Za-z0-9_]*)*", name):
        raise FflightError(f"--namespace '{name}': a ROS namespace is words of letters, digits and _ "
                           "separated by /, each starting with a letter")
    return "/" + name if name else ""


def choose_domain():
    """(domain id, lock) of a ROS domain no other fflight run on this machine holds; ROS_DOMAIN_ID wins if set."""
    if os.environ.get("ROS_DOMAIN_ID"):
        return int(os.environ["ROS_DOMAIN_ID"]), None
    lock_dir = Path(tempfile.gettempdir())
    start = os.getpid() % len(DOMAIN_RANGE)
    for i in range(len(DOMAIN_RANGE)):
        domain = DOMAIN_RANGE[(start + i) % len(DOMAIN_RANGE)]
        fh = open(lock_dir / f"fflight-domain-{domain}.lock", "w")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            continue
        return domain, fh
    raise FflightError("no free ROS domain id (every one from 1 to 100 is in use)")


def _note_path(pid: int) -> Path:
    return Path(tempfile.gettempdir()) / f"fflight-launch-{pid}.json"


def _leave_note(domain: int, scenario: str, namespace: str) -> Path:
    """The note `fflight topic` and `fflight param` read to find this launch's domain."""
    import json
    path = _note_path(os.getpid())
    path.write_text(json.dumps({"pid": os.getpid(), "domain": domain, "scenario": scenario,
                                "namespace": namespace, "started": time.time()}))
    return path


def running_launches() -> list[dict]:
    """The notes of the launches running on this machine, oldest first (stale ones skipped)."""
    import json
    notes = []
    for path in Path(tempfile.gettempdir()).glob("fflight-launch-*.json"):
        try:
            note = json.loads(path.read_text())
            os.kill(int(note["pid"]), 0)
        except (OSError, ValueError, KeyError, TypeError):
            continue                  # gone (or not ours to signal: another user's)
        notes.append(note)
    return sorted(notes, key=lambda n: n.get("started", 0.0))


def _die_with_parent() -> None:
    """In the child: get SIGINT when the launcher dies, so no node outlives it."""
    libc = ctypes.CDLL("libc.so.6", use_errno=True)
    libc.prctl(1, signal.SIGINT)  # PR_SET_PDEATHSIG


class Launch:
    """One distributed run: children, the launcher's own listener node, and the outcome."""

    def __init__(self, scenario_ref: str, bag: Path, *, mode: str = "lockstep", seed: int | None = None,
                 duration_s: float | None = None, composed: bool = False, config_dir: Path | None = None,
                 progress: bool = True, total_ticks: int = 0, dt: float = 0.02, warmup_ticks: int = 0,
                 label: str = "run", nodes=None, parameters: dict | None = None, namespace: str = "",
                 foxglove: int | None = None):
        self.params = {"scenario": str(scenario_ref), "bag": str(bag), "mode": mode,
                       "seed": -1 if seed is None else int(seed),
                       "duration_s": -1.0 if duration_s is None else float(duration_s),
                       "config_dir": str(config_dir or "")}
        self.composed = composed
        #: the port of a live Foxglove view of every topic (nodes/live_view.py), or None
        self.foxglove = foxglove
        #: node -> {parameter: value} of a checked params file (nodes/params.py), handed to the nodes as a file
        self.parameters = parameters or {}
        self.params_file: Path | None = None
        #: the run's ROS namespace ("" or "/NAME"): every node and topic under it
        self.namespace = namespace
        #: the nodes started here (default all); the rest run elsewhere on the same ROS domain (another host)
        self.nodes = list(NODES) if nodes is None else [n for n in NODES if n in nodes]
        self.progress = progress
        self.total, self.dt, self.warmup = total_ticks, dt, warmup_ticks
        self.label = label
        self.children: dict[str, subprocess.Popen] = {}
        self.logs: dict[str, Path] = {}
        self.tick = 0
        self.done = None
        self.stopped = ""
        self.error = ""
        self.wall = 0.0
        self.t_started = self.t_done = None
        #: the nodes that said "ready", and when the clock was last heard [monotonic s]
        self.ready: set[str] = set()
        self.t_heard = None

    def _ros_args(self, name: str) -> list[str]:
        out = ["--ros-args"]
        if self.params_file is not None:
            out += ["--params-file", str(self.params_file)]
        if self.namespace:
            out += ["-r", f"__ns:={self.namespace}"]
        for key, value in self.params.items():
            if key == "bag" and name not in ("recorder", "composed"):
                continue
            text = repr(value) if isinstance(value, float) else str(value)
            out += ["-p", f"{key}:={text}" if text else f"{key}:=''"]
        return out

    def _spawn(self, names, env, log_dir: Path) -> None:
        for name in names:
            log = log_dir / f"{name}.log"
            self.logs[name] = log
            with open(log, "wb") as fh:
                self.children[name] = subprocess.Popen(
                    [sys.executable, "-m", "fflight_ros.nodes", name, *self._ros_args(name)],
                    stdin=subprocess.DEVNULL, stdout=fh, stderr=subprocess.STDOUT, env=env,
                    start_new_session=True, preexec_fn=_die_with_parent)

    def run(self) -> dict:
        """Start, watch and stop the run; returns {'ticks', 'wall_s', 'real_time_factor', 'stopped', 'domain'}."""
        domain, lock = choose_domain()
        env = dict(os.environ)
        env["ROS_DOMAIN_ID"] = str(domain)
        env.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        os.environ.update({k: env[k] for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE")})
        interrupted = False
        ns = (f" in namespace {self.namespace} (its clock: {self.namespace}/clock)" if self.namespace else "")
        view = f"; Foxglove: ws://127.0.0.1:{self.foxglove}" if self.foxglove is not None else ""
        print(f"fflight launch: {self.label}{ns} (pid {os.getpid()}) on ROS domain {domain} "
              f"(fflight topic and fflight param find it; other ROS tools: export ROS_DOMAIN_ID={domain}){view}",
              file=sys.stderr, flush=True)
        note = _leave_note(domain, self.label, self.namespace)
        remove_dead_files()     # the ports this run's participants take may be dead ones' of an earlier run
        with tempfile.TemporaryDirectory(prefix="fflight-launch-") as tmp:
            names = ["composed"] if self.composed else self.nodes
            import rclpy
            from rclpy.experimental import EventsExecutor
            context = rclpy.Context()
            rclpy.init(context=context, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
            listener = _listener(context, self)
            executor = EventsExecutor(context=context)
            executor.add_node(listener)
            live = _live_view(context, self) if self.foxglove is not None else None
            if live is not None:
                executor.add_node(live[1])
            bar = _ProgressBar(self) if self.progress else None
            t0 = time.monotonic()
            previous = signal.signal(signal.SIGINT, _raise_interrupt)
            try:
                if self.parameters:
                    self.params_file = write_params_file(self.parameters, Path(tmp) / "params.yaml", self.namespace)
                self._spawn(names, env, Path(tmp))
                t_spawned = time.monotonic()
                while True:
                    executor.spin_once(timeout_sec=0.1)
                    overdue = self._overdue(time.monotonic(), t_spawned)
                    if overdue:
                        self.error = overdue
                        break
                    if bar is not None:
                        bar.show(self.tick, time.monotonic() - (self.t_started or t0))
                    dead = self._dead_child()
                    if self.done is not None and all(p.poll() == 0 for p in self.children.values()):
                        break               # without the clock here: every node here finished
                    if dead:
                        name, code = dead
                        if self.done is not None and name in ("clock", "composed"):
                            if code == 0:
                                break
                        self.error = f"node '{name}' exited with status {code} at tick {self.tick}"
                        tail = _tail(self.logs[name])
                        if tail:
                            self.error += f": {tail}"
                        break
            except KeyboardInterrupt:
                interrupted = True
                self.error = f"interrupted at tick {self.tick}"
            finally:
                signal.signal(signal.SIGINT, previous)
                self.wall = time.monotonic() - t0
                signalled = self._stop_all()
                if live is not None:
                    live[0].stop()
                if bar is not None:
                    bar.close()
                if not signalled:
                    # after children ended by a signal the middleware's teardown can crash, as a
                    # node's can (docs/faults.md): the process ends without it (cli.cmd_launch)
                    executor.shutdown()
                    listener.destroy_node()
                    rclpy.try_shutdown(context=context)
                remove_dead_files()     # and what its children, if ended by a signal, left there
                if lock is not None:
                    lock.close()
                note.unlink(missing_ok=True)
        if interrupted:
            raise KeyboardInterrupt
        ticks = max(0, self.tick - self.warmup)
        # speed counts from the first tick to the last: start-up (imports, trims, discovery) is not in it
        ran = (self.t_done or time.monotonic()) - (self.t_started or t0)
        return {"ticks": ticks, "wall_s": self.wall, "run_wall_s": ran,
                "real_time_factor": self.tick * self.dt / max(ran, 1e-9),
                "stopped": self.stopped, "error": self.error, "domain": domain}

    def _overdue(self, now: float, t_spawned: float) -> str:
        """Why a run whose clock runs here is overdue, or "": not started, or the clock not heard,
        for the clock's own timeout and WATCHDOG_MARGIN_S more."""
        if "clock" not in self.nodes or self.done is not None:
            return ""
        if self.t_started is None:
            if now - t_spawned > START_BOUND_S:
                missing = ", ".join(sorted(set(NODES) - self.ready)) or "none"
                return f"not started after {START_BOUND_S:.0f} s (no \"ready\" from: {missing})"
        elif now - self.t_heard > SILENCE_BOUND_S:
            return f"no word from the clock for {SILENCE_BOUND_S:.0f} s after tick {self.tick}"
        return ""

    def _dead_child(self):
        for name, p in self.children.items():
            code = p.poll()
            if code is not None and (code != 0 or name in ("clock", "composed")):
                return name, code
        return None

    def _stop_all(self) -> bool:
        """After a normal end let the children exit by themselves; then SIGINT (the recorder last, it
        finalizes its file on it) and SIGKILL whatever is still there after the grace period (after a
        failure, FAILED_GRACE_S for all but the recorder).
        Whether any child ended by a signal, this launcher's or another's."""
        order = [n for n in self.children if n != "recorder"] + (["recorder"] if "recorder" in self.children else [])
        if self.done is not None and not self.error:
            _wait_all([self.children[n] for n in order], GRACE_S)
        signalled = False
        for name in order:
            if self.children[name].poll() is None:
                self.children[name].send_signal(signal.SIGINT)
                signalled = True
        if self.error:
            others = [self.children[n] for n in order if n not in ("recorder", "composed")]
            _wait_all(others, FAILED_GRACE_S)
            for p in others:
                if p.poll() is None:
                    p.kill()
        _wait_all([self.children[n] for n in order], GRACE_S)
        for p in self.children.values():
            if p.poll() is None:
                p.kill()
                p.wait()
        return signalled or any(p.returncode < 0 for p in self.children.values())


def _wait_all(procs, timeout: float) -> None:
    deadline = time.monotonic() + timeout
    for p in procs:
        try:
            p.wait(timeout=max(0.01, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            pass


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt


def _tail(path: Path) -> str:
    try:
        lines = [ln for ln in path.read_text(errors="replace").splitlines() if ln.strip()]
    except OSError:
        return ""
    return lines[-1].strip() if lines else ""


def _live_view(context, launch: Launch):
    """(LiveView, its node): every recorded topic, /rosout and the run events served to Foxglove."""
    from rclpy.node import Node

    from ..sim.topics import EVENTS_TOPIC, ROSOUT_TOPIC
    from .base import EVENT_QOS, ROSOUT_QOS, _qos
    from .graph import RECORDED_TOPICS
    from .live_view import LiveView, run_schemas, serve_topics
    view = LiveView(run_schemas((*RECORDED_TOPICS, EVENTS_TOPIC, ROSOUT_TOPIC)), launch.foxglove)
    node = Node("live_view", context=context, namespace=launch.namespace or None)
    serve_topics(node, view, lambda t: {EVENTS_TOPIC: EVENT_QOS, ROSOUT_TOPIC: ROSOUT_QOS}.get(t) or _qos(t))
    return view, node


def _listener(context, launch: Launch):
    """The launcher's node: the clock's progress, stops and the end of the run from /fflight/events."""
    from rclpy.node import Node

    from ..sim.topics import EVENT_TYPE, EVENTS_TOPIC, decode_event
    from .base import EVENT_QOS, msg_class, ros_name

    node = Node("launcher", context=context, namespace=launch.namespace or None)

    def on_event(data):
        e = decode_event(data)
        if e.node == "clock":
            launch.t_heard = time.monotonic()
        if e.event == "ready":
            launch.ready.add(e.node)
        elif e.event == "progress":
            launch.tick = max(launch.tick, e.tick)
        elif e.event == "stopped" and not launch.stopped:
            launch.stopped = e.detail
        elif e.event == "error" and not launch.error:
            launch.error = f"{e.node}: {e.detail}"
        elif e.event == "started":
            launch.t_started = time.monotonic()
        elif e.event == "done":
            launch.t_done = time.monotonic()
            launch.tick = max(launch.tick, e.tick)
            launch.done = e.tick
    node.create_subscription(msg_class(EVENT_TYPE), ros_name(EVENTS_TOPIC), on_event, EVENT_QOS, raw=True)
    return node


class _ProgressBar:
    """Progress on stderr: sim time and real-time factor (tqdm)."""

    def __init__(self, launch: Launch):
        from tqdm import tqdm
        self.launch = launch
        self.bar = tqdm(total=launch.total, unit="tick", mininterval=0.5, desc=launch.label, file=sys.stderr)

    def show(self, tick: int, wall: float) -> None:
        if tick > self.bar.n:
            self.bar.update(tick - self.bar.n)
            sim = tick * self.launch.dt
            self.bar.set_postfix_str(f"sim {sim:.0f} s, RTF {sim / max(wall, 1e-9):.1f}x")

    def close(self) -> None:
        self.bar.close()
