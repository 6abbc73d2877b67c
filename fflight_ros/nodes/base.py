"""What every fflight node shares: parameters, QoS, raw topics paired by tick, the ready handshake, run events.

QoS (sim/qos.py, docs/distributed.md): data topics and the clock are reliable, volatile, keep
last 200; with the clock never more than ``RECORDER_WINDOW_TICKS`` ahead of the recorder, no
writer ever replaces a sample a reader has not acknowledged, so nothing is dropped in
lockstep. /fflight/events is reliable and transient-local, so a late joiner still
sees who is ready.
"""
from __future__ import annotations

import dataclasses
import importlib
import math
import os
import sys
import time

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.task import Future
from rclpy.time import Time
from rosbags.interfaces import Qos, QosDurability, QosHistory, QosLiveliness, QosReliability, QosTime

from ..config import FflightError, RecordingFailed
from ..sim.components import RunSetup, RunStopped, stop_reason
from ..sim.parameters import to_json
from ..sim.qos import DATA_DEPTH, RELIABILITY, durability
from ..sim.topics import (
    CLOCK_TOPIC,
    EVENT_TYPE,
    EVENTS_TOPIC,
    decode,
    decode_event,
    encode,
    encode_event,
    frame_prefix,
    header_ns,
    topic_type,
)
from .graph import GRAPH, PREVIOUS_TICK, expected_subscribers

__all__ = ["DATA_QOS", "EVENT_QOS", "ROSOUT_QOS", "offer", "ros_name", "check_messages", "BUILD_MESSAGES",
           "RECORDER_WINDOW_TICKS", "msg_class", "FlightNode", "TickNode", "spin_nodes",
           "main_for", "entry_point", "end_process"]


def _qos(topic: str) -> QoSProfile:
    """The publishers' and subscriptions' QoS of ``topic`` (sim/qos.py, which the recordings state)."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=DATA_DEPTH,
                      reliability=ReliabilityPolicy[RELIABILITY.upper()],
                      durability=DurabilityPolicy[durability(topic).upper()])


DATA_QOS = _qos(CLOCK_TOPIC)
EVENT_QOS = _qos(EVENTS_TOPIC)
#: a subscription to /rosout that also gets what the loggers said before it joined (rcl's rosout
#: publishers are transient-local, keep last 1000)
ROSOUT_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)


def ros_name(topic: str) -> str:
    """The name a node uses for one of the run's topics: relative (resolved in the node's
    namespace), so "/follower/state" is /f2/follower/state under ``-r __ns:=/f2``."""
    return topic.lstrip("/")


def run_parameter(node, name: str, default, description: str):
    """Declare one of the run's own parameters (the scenario, the recording, the pace, ...) on ``node``:
    read-only with its description, since fflight's options choose it at the start; its value."""
    return node.declare_parameter(name, default, ParameterDescriptor(description=description, read_only=True)).value


def _descriptor(t) -> ParameterDescriptor:
    """A tunable's ROS descriptor: description, read-only, and its range where it has one."""
    d = ParameterDescriptor(description=t.description, read_only=True)
    if isinstance(t.default, bool) or (t.lo is None and t.hi is None):
        return d
    lo = -math.inf if t.lo is None else t.lo
    hi = math.inf if t.hi is None else t.hi
    if isinstance(t.default, int):
        d.integer_range = [IntegerRange(from_value=int(max(lo, -2 ** 63)), to_value=int(min(hi, 2 ** 63 - 1)), step=1)]
    elif isinstance(t.default, float):
        d.floating_point_range = [FloatingPointRange(from_value=float(lo), to_value=float(hi), step=0.0)]
    return d


def offer(profile) -> Qos:
    """An endpoint's QoS as the graph reports it (rclpy QoSProfile), as a recording states it (rosbags Qos)."""
    def rmw_time(d):
        return QosTime(*divmod(d.nanoseconds, 1_000_000_000))
    return Qos(QosHistory[profile.history.name], profile.depth, QosReliability[profile.reliability.name],
               QosDurability[profile.durability.name], rmw_time(profile.deadline), rmw_time(profile.lifespan),
               QosLiveliness[profile.liveliness.name], rmw_time(profile.liveliness_lease_duration),
               profile.avoid_ros_namespace_conventions)

#: the clock never runs more ticks than this ahead of what the recorder has (< DATA_QOS depth)
RECORDER_WINDOW_TICKS = 50

#: how long [s] a finished process keeps spinning so its last messages are delivered
LINGER_S = 0.3
#: the longest [s] a node's spin waits before it looks at its context again: the events executor's
#: SIGINT wake-up can be lost between two of its runs, and then Ctrl-C (or the launcher's stop after a
#: node died) waits out this timeout (1 s gave stops of up to 0.8 s, 0.1 s at most 0.04 s)
SPIN_TIMEOUT_S = 0.1



#: how to build fflight_msgs, where it is missing (README, "In a ROS 2 workspace")
BUILD_MESSAGES = ("`colcon build --base-paths src src/fflight_ros/msg_defs` in a workspace, `make setup` in a "
                  "checkout")


def msg_class(type_name: str):
    """rclpy message class of an fflight_msgs type name or a full name such as rosgraph_msgs/msg/Clock."""
    pkg, name = ("fflight_msgs", type_name) if "/" not in type_name else (type_name.split("/")[0],
                                                                          type_name.split("/")[-1])
    try:
        return getattr(importlib.import_module(f"{pkg}.msg"), name)
    except (ImportError, AttributeError):
        if pkg == "fflight_msgs":
            raise FflightError(f"the message package fflight_msgs is not built ({pkg}/msg/{name} missing): "
                               f"build it with {BUILD_MESSAGES}") from None
        raise FflightError(f"message type {pkg}/msg/{name} is not installed (the ROS package {pkg})") from None


def check_messages() -> None:
    """Import the message class of every topic a run uses, so a missing package is one line before
    anything starts (FflightError naming what builds it)."""
    from .graph import RECORDED_TOPICS
    for topic in RECORDED_TOPICS:
        msg_class(topic_type(topic))
    msg_class(EVENT_TYPE)


def _given_overrides(node: Node) -> dict:
    """The parameter values the command line and params files gave ``node``. rclpy has no public
    getter for them; its Node keeps them in ``_parameter_overrides`` (rclpy is pinned, and
    tests/test_nodes.py fails when that changes)."""
    return node._parameter_overrides


def _time_source(node: Node):
    """``node``'s rclpy TimeSource, which subscribes to /clock when use_sim_time is set. rclpy has no
    public accessor for it: ``Node._time_source`` (tests/test_nodes.py fails when that changes)."""
    return node._time_source


class FlightNode(Node):
    """An fflight node: run parameters, raw publishers, run events and the ready handshake.

    ROS parameters (every node): ``scenario`` (name under config/scenarios/ or a YAML path),
    ``config_dir`` (empty: the package's config/), ``seed`` and ``duration_s`` (negative: the
    scenario's), ``graph_nodes`` (the nodes of this run, for the handshake); and, declared by
    :meth:`declare_tunables` once the run's configuration is loaded, the tunables of the node's
    component (sim/parameters.py, docs/ros-interface.md). Every topic name is relative (:func:`ros_name`).
    """

    def __init__(self, name: str, *, context=None, cli_args=None, sim_time: bool = True):
        # every topic is relative (ros_name), so `-r __ns:=/f2` moves the whole run
        super().__init__(name, context=context, cli_args=cli_args)
        # sim time unless the command line or a params file says otherwise
        if "use_sim_time" not in _given_overrides(self):
            self.set_parameters([Parameter("use_sim_time", value=sim_time)])
        #: the node's ROS clock when it runs on sim time: set to the sim time of each tick the node
        #: works on (set_sim_time), instead of by a /clock subscription per node (rclpy's TimeSource:
        #: one delivery per node and tick that nothing computed depends on)
        self.sim_clock = None
        if self.get_parameter("use_sim_time").value:
            _time_source(self).detach_node()
            self.sim_clock = self.get_clock()
        self.role = name
        #: before each frame id of what the node publishes: its namespace's (sim/topics.frame_prefix)
        self.frame_prefix = frame_prefix(self.get_namespace())
        #: this node's tunables with the values its component uses, as one line of JSON
        self.parameter_json = ""
        self.scenario_ref = run_parameter(self, "scenario", "es_nominal", "the scenario: a name in config/scenarios "
                                          "or a YAML path")
        self.config_dir = run_parameter(self, "config_dir", "", "the configuration folder ('': the shipped one)") \
            or None
        self.seed = run_parameter(self, "seed", -1, "the turbulence seed (-1: the scenario's)")
        self.duration = run_parameter(self, "duration_s", -1.0, "simulated seconds (-1: the scenario's)")
        self.graph_nodes = tuple(run_parameter(self, "graph_nodes", list(GRAPH), "the nodes of the run's graph"))
        self.finished = Future()
        self._pubs: dict = {}
        self._subs: list = []
        self._ready = False
        self._events = self.create_publisher(msg_class(EVENT_TYPE), ros_name(EVENTS_TOPIC), EVENT_QOS)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._ready_timer = None
        self._parameters_said = False

    # -- run configuration -------------------------------------------------------------
    def load_run(self):
        """(Models, Scenario) of this run, with the seed and duration parameters applied."""
        from pathlib import Path

        from ..sim.setup import Models
        models = Models(Path(self.config_dir) if self.config_dir else None)
        scenario = models.config.scenario(self.scenario_ref)
        changes = {}
        if self.seed >= 0:
            changes["seed"] = int(self.seed)
        if self.duration > 0:
            changes["duration_s"] = float(self.duration)
        return models, dataclasses.replace(scenario, **changes)

    def load_setup(self):
        """(Models, Scenario, RunSetup) of this run, this node's tunables declared and applied."""
        models, scenario = self.load_run()
        setup = RunSetup(models, scenario)
        self.declare_tunables(setup)
        return models, scenario, setup

    def declare_tunables(self, setup) -> None:
        """Declare this node's tunables as read-only ROS parameters (a change mid-run would break
        lockstep) with their range and the run's configuration as default; give ``setup`` the values
        set on the command line or in a params file. A bad value: FflightError naming it."""
        values = {}
        tunables = setup.tunables(self.role)
        for t in tunables:
            default = list(t.default) if isinstance(t.default, tuple) else t.default
            try:
                value = self.declare_parameter(t.name, default, _descriptor(t)).value
            except ParameterException as exc:
                raise FflightError(f"parameter {t.name}: {str(exc).splitlines()[0]}") from None
            if isinstance(t.default, tuple):
                value = tuple(float(v) for v in value)
            if value != t.default:
                values[t.name] = value
        setup.set_parameters(self.role, values)
        self.parameter_json = to_json(setup.parameter_values(self.role)) if tunables else ""

    # -- topics --------------------------------------------------------------------------
    def publisher(self, topic: str, qos=None):
        """The node's publisher of ``topic``, with the topic's QoS (sim/qos.py) unless ``qos`` says otherwise."""
        pub = self.create_publisher(msg_class(topic_type(topic)), ros_name(topic), qos or _qos(topic))
        self._pubs[topic] = pub
        return pub

    def raw_subscription(self, topic: str, callback, qos=DATA_QOS):
        sub = self.create_subscription(msg_class(topic_type(topic)), ros_name(topic), callback, qos, raw=True)
        self._subs.append(sub)
        return sub

    def set_sim_time(self, ns: int) -> None:
        """The node's ROS clock to sim time ``ns`` [ns] (nodes on sim time; a no-op otherwise)."""
        if self.sim_clock is not None:
            self.sim_clock.set_ros_time_override(Time(nanoseconds=ns, clock_type=ClockType.ROS_TIME))

    def event(self, event: str, tick: int = 0, detail: str = "", dt_ns: int = 0) -> None:
        """Publish a run event; all but the recorder's progress and a node's parameters also go to the
        node's log (/rosout)."""
        self._events.publish(encode_event(tick, self.role, event, detail, dt_ns))
        if event not in ("progress", "parameters"):
            text = f"tick {tick}: {event}" + (f": {detail}" if detail else "")
            (self.get_logger().error if event in ("stopped", "error") else self.get_logger().info)(text)

    def listen_for_done(self) -> None:
        """Finish when the clock says the run is done."""
        def on_event(data):
            e = decode_event(data)
            self.on_event(e.node, e.event, e.tick, e.detail)
        self.raw_subscription(EVENTS_TOPIC, on_event, EVENT_QOS)

    def on_event(self, node: str, event: str, tick: int, detail: str) -> None:
        if event == "done" and not self.finished.done():
            self.finished.set_result(tick)

    # -- ready handshake -----------------------------------------------------------------
    def start_handshake(self) -> None:
        """Say "ready" once every publisher sees its subscribers and every subscription its publisher."""
        self._ready_timer = self.create_timer(0.05, self._check_ready, clock=self._steady)

    def _check_ready(self) -> None:
        if self._ready:
            return
        if self.parameter_json and not self._parameters_said:
            # what this node runs with, for the recording's fflight_parameters record
            self.event("parameters", 0, self.parameter_json)
            self._parameters_said = True
        for topic, pub in self._pubs.items():
            expected = expected_subscribers(topic, self.graph_nodes)
            if pub.get_subscription_count() < expected:
                return
        if any(sub.get_publisher_count() < 1 for sub in self._subs):
            return
        self._ready = True
        self._ready_timer.cancel()
        self.event("ready")


class TickNode(FlightNode):
    """A node that answers tick k once it holds every input of tick k (inputs paired by their tick).

    Its topics are its row of GRAPH: ``on_tick(k, *inputs)`` gets the decoded inputs in that
    row's order (one of the previous tick, PREVIOUS_TICK, is None at tick 0) and returns
    [(topic, object)] to encode and publish in that order. A subclass sets ``NAME`` and builds
    its component in ``build(setup)``. Two optional hooks move work off the tick's critical path
    without changing a value: ``after_tick(k)`` runs once tick k's outputs are published, and
    ``on_arrival(topic, k, obj)`` runs when an input of tick k arrives, before it is paired.
    """

    NAME = ""

    def __init__(self, **kw):
        super().__init__(self.NAME, **kw)
        self.models, self.scenario, self.setup = self.load_setup()
        self.dt_ns = self.setup.dt_ns
        self.total_ticks = self.setup.warmup_ticks + self.setup.run_ticks
        self._inputs: list = []
        self._buffers: list = []
        self._next = 0
        self._stopped = False
        self.build(self.setup)
        subscribed, published = GRAPH[self.NAME]
        for topic in subscribed:
            self.add_input(topic, shift=1 if topic in PREVIOUS_TICK.get(self.NAME, ()) else 0)
        for topic in published:
            self.publisher(topic)
        self.listen_for_done()
        self.start_handshake()

    def build(self, setup) -> None:  # pragma: no cover - every node defines it
        """Make the node's component from the run's RunSetup."""
        raise NotImplementedError

    def add_input(self, topic: str, shift: int = 0) -> None:
        """Subscribe to ``topic``; its message of tick j feeds tick j + shift."""
        buf: dict = {}
        self._inputs.append(shift)
        self._buffers.append(buf)
        if topic == CLOCK_TOPIC:
            dt_ns = self.dt_ns

            def on_message(data):
                buf[header_ns(data) // dt_ns + shift] = None
                self._advance()
        elif type(self).on_arrival is TickNode.on_arrival:
            def on_message(data):
                k, obj = decode(topic, data)
                buf[k + shift] = obj
                self._advance()
        else:
            def on_message(data):
                k, obj = decode(topic, data)
                if not self._stopped and k + shift < self.total_ticks:
                    self._guarded(k + shift, self.on_arrival, topic, k, obj)
                buf[k + shift] = obj
                self._advance()
        self.raw_subscription(topic, on_message)

    def _advance(self) -> None:
        while not self._stopped and self._next < self.total_ticks:
            k = self._next
            for shift, buf in zip(self._inputs, self._buffers):
                if k >= shift and k not in buf:
                    return
            args = [buf.pop(k) if k >= shift else None for shift, buf in zip(self._inputs, self._buffers)]
            self.set_sim_time(k * self.dt_ns)
            outputs = self._guarded(k, self.on_tick, k, *args)
            if self._stopped:
                return
            for topic, obj in outputs:
                self._pubs[topic].publish(encode(topic, k, self.dt_ns, obj, self.frame_prefix))
            self._next = k + 1
            self._guarded(k, self.after_tick, k)

    def _guarded(self, k: int, work, *args):
        """work(*args); a stopped run (lost control, divergence) says "stopped" for tick k instead."""
        try:
            return work(*args)
        except (RunStopped, FloatingPointError) as exc:
            self._stopped = True
            self.event("stopped", k, stop_reason(exc, k * self.dt_ns / 1e9), self.dt_ns)
            return None

    def on_tick(self, k: int, *inputs):  # pragma: no cover - every node defines it
        """[(topic, object)] of tick k from its inputs."""
        raise NotImplementedError

    def on_arrival(self, topic: str, k: int, obj) -> None:
        """Work an input of tick k allows at once (default: none)."""

    def after_tick(self, k: int) -> None:
        """Work left once tick k's outputs are published (default: none)."""


def spin_nodes(nodes, executor) -> None:
    """Spin until every node is finished (or shutdown: Ctrl-C)."""
    for n in nodes:
        executor.add_node(n)
    try:
        for n in nodes:
            while not n.finished.done():
                executor.spin_until_future_complete(n.finished, timeout_sec=SPIN_TIMEOUT_S)
                if not n.context.ok():
                    return
        # a moment more for the last reliable messages (the clock's "done") to be delivered
        deadline = time.monotonic() + LINGER_S
        while time.monotonic() < deadline and nodes[0].context.ok():
            executor.spin_once(timeout_sec=0.05)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass


def end_process(status: int):
    """Leave a node or launcher process whose files are closed: stdio flushed, then ``os._exit``.
    The interpreter's own teardown (module and object finalisation, about 0.35 s of CPU a node
    process) is skipped: nine processes ending at once spend 1.3 s of two cores on it, most of what
    a stopped run takes to end; and its finalizers would run a middleware teardown that a process
    ended after a signal leaves out."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


def entry_point(*factories):
    """The console-script main of a process running ``factories`` (node classes); it ends the process."""
    def main(args=None) -> int:
        end_process(main_for(*factories, args=args))
    main.__doc__ = f"Run {', '.join(f.__name__ for f in factories)} in this process."
    return main


def main_for(*factories, args=None) -> int:
    """Process entry point: build the nodes, spin them on one events executor, exit cleanly.

    Bad configuration gives a one-line error and exit status 2.
    """
    from rclpy.experimental import EventsExecutor
    args = sys.argv if args is None else args
    program = os.path.basename(args[0])      # the node's name (`python -m fflight_ros.nodes NAME`) or executable
    rclpy.init(args=args)
    nodes = []
    status = 0
    stopped = False
    try:
        for make in factories:
            nodes.append(make())
        spin_nodes(nodes, EventsExecutor())
        stopped = not all(n.finished.done() for n in nodes)
    except RecordingFailed as exc:      # the run failed (its disk full), not its input
        print(f"fflight {program}: {exc}", file=sys.stderr)
        status = 1
    except FflightError as exc:
        print(f"fflight {program}: {exc}", file=sys.stderr)
        status = 2
    except (KeyboardInterrupt, ExternalShutdownException):
        stopped = True
    finally:
        for n in nodes:
            close = getattr(n, "close", None)
            if close is not None:
                close()
        if stopped:
            # stopped by a signal (the launcher's, after a node died): the files are closed, and the
            # middleware's teardown can wait on the dead peer for seconds, or crash (docs/faults.md)
            end_process(status)
        for n in nodes:
            n.destroy_node()
        rclpy.try_shutdown()
    return status
