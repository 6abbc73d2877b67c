"""Node tests in-process: a private rclpy Context, an explicit executor, messages in, messages out.

Each node must publish exactly what its component computes from the same inputs, pair
its inputs by tick whatever order they arrive in, and (the clock) hold tick k+1 back
until command(k) is in.
"""
import time

import numpy as np
import pytest
import rclpy
from rclpy.experimental import EventsExecutor
from rclpy.node import Node

from fflight_ros.models.aircraft import Commands
from fflight_ros.models.link import LinkFrame
from fflight_ros.nodes.aircraft import LeaderNode
from fflight_ros.nodes.base import DATA_QOS, EVENT_QOS, msg_class
from fflight_ros.nodes.clock import ClockNode
from fflight_ros.nodes.control import ComplementaryFilterNode, FormationHoldNode
from fflight_ros.sim.components import LeaderWithAutopilot, LinkedFormationHold, RunSetup, complementary_filter
from fflight_ros.sim.scenario import SeparationPoint
from fflight_ros.sim.topics import (
    CLOCK_TOPIC,
    EVENTS_TOPIC,
    RECORDED_PROGRESS_TOPIC,
    decode,
    encode,
    encode_event,
    header_ns,
    topic_type,
)


@pytest.fixture
def ros():
    """(context, executor, probe node) with a private Context; everything torn down after the test."""
    context = rclpy.Context()
    rclpy.init(context=context)
    executor = EventsExecutor(context=context)
    probe = Node("probe", context=context)
    executor.add_node(probe)
    nodes = [probe]
    yield context, executor, probe, nodes
    executor.shutdown()
    for n in nodes:
        n.destroy_node()
    rclpy.try_shutdown(context=context)


def _add(ros, node):
    _, executor, _, nodes = ros
    executor.add_node(node)
    nodes.append(node)
    return node


def _collect(probe, topic):
    got = []
    probe.create_subscription(msg_class(topic_type(topic)), topic, got.append, DATA_QOS, raw=True)
    return got


def _spin_until(executor, condition, timeout=20.0):
    deadline = time.monotonic() + timeout
    while not condition() and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    return condition()


def _wait_matched(executor, pubs, timeout=20.0):
    assert _spin_until(executor, lambda: all(p.get_subscription_count() >= 1 for p in pubs), timeout)


ARGS = ["--ros-args", "-p", "scenario:=es_nominal", "-p", "graph_nodes:=['clock']"]


def test_complementary_filter_node_is_its_component(models, ros):
    context, executor, probe, _ = ros
    _add(ros, ComplementaryFilterNode(context=context, cli_args=ARGS))
    out = _collect(probe, "/follower/command")
    pub = probe.create_publisher(msg_class("ActuatorCommand"), "/follower/demand", DATA_QOS)
    _wait_matched(executor, [pub])
    from fflight_ros.sim.scenario import load_scenario
    s = RunSetup(models, load_scenario("es_nominal"))
    reference = complementary_filter(s)
    trim = s.follower_trim
    rng = np.random.default_rng(3)
    demands = [Commands(trim.delta_e, float(rng.normal(0, 0.05)), float(rng.normal(0, 0.02)), trim.T_h, 0.0)
               for _ in range(30)]
    for k, d in enumerate(demands):
        pub.publish(encode("/follower/demand", k, s.dt_ns, d))
    assert _spin_until(executor, lambda: len(out) == len(demands))
    for k, (data, d) in enumerate(zip(out, demands)):
        assert data == encode("/follower/command", k, s.dt_ns, reference.step(d))


def test_formation_hold_pairs_inputs_by_tick(models, ros):
    """Inputs of ticks 0-2 arrive topic by topic (all of one topic first): outputs still go by tick,
    and tick k follows the separation command of tick k-1 (the initial separation at tick 0)."""
    context, executor, probe, _ = ros
    _add(ros, FormationHoldNode(context=context, cli_args=ARGS))
    out = _collect(probe, "/follower/demand")
    from fflight_ros.sim.scenario import load_scenario
    s = RunSetup(models, load_scenario("es_nominal"))
    lead, fol = s.initial_reports
    cmds = [SeparationPoint(10.0, 1.45 - 0.2 * k, -0.45 + 0.2 * k) for k in range(3)]
    pubs = {t: probe.create_publisher(msg_class(topic_type(t)), t, DATA_QOS)
            for t in ("/follower/separation_command", "/link/leader_state", "/follower/state")}
    _wait_matched(executor, pubs.values())
    for k in range(3):
        pubs["/follower/separation_command"].publish(encode("/follower/separation_command", k, s.dt_ns, cmds[k]))
    frames = [LinkFrame(True, "none", k, lead) for k in range(3)]
    for k in range(3):
        pubs["/link/leader_state"].publish(encode("/link/leader_state", k, s.dt_ns, frames[k]))
    _spin_until(executor, lambda: False, timeout=0.3)
    assert out == []                          # no follower state yet: nothing may come out
    for k in range(3):
        pubs["/follower/state"].publish(encode("/follower/state", k, s.dt_ns, fol))
    assert _spin_until(executor, lambda: len(out) == 3)
    reference = LinkedFormationHold(s)
    expected = [encode("/follower/demand", k, s.dt_ns,
                       reference.step(k, fol, frames[k], cmds[k - 1] if k else None)[0]) for k in range(3)]
    assert [decode("/follower/demand", data)[0] for data in out] == [0, 1, 2]
    assert out == expected
    # with the command of the same tick the demands would differ (the shift is what the node does)
    same_tick = LinkedFormationHold(s)
    assert [encode("/follower/demand", k, s.dt_ns, same_tick.step(k, fol, frames[k], cmds[k])[0])
            for k in range(3)] != out


def test_leader_node_is_its_component(models, ros):
    context, executor, probe, _ = ros
    _add(ros, LeaderNode(context=context, cli_args=ARGS))
    states, commands = _collect(probe, "/leader/state"), _collect(probe, "/leader/command")
    pub = probe.create_publisher(msg_class("Gust"), "/leader/gust", DATA_QOS)
    _wait_matched(executor, [pub])
    from fflight_ros.sim.scenario import load_scenario
    s = RunSetup(models, load_scenario("es_nominal"))
    reference = LeaderWithAutopilot(s)
    gusts = np.random.default_rng(5).normal(0.0, 0.5, (20, 6)) * [1, 1, 1, 0.001, 0.001, 0.001]
    for k, g in enumerate(gusts):
        pub.publish(encode("/leader/gust", k, s.dt_ns, g))
    assert _spin_until(executor, lambda: len(commands) == len(gusts))
    for k, g in enumerate(gusts):
        state, cmd = reference.step(k, g)
        assert states[k] == encode("/leader/state", k, s.dt_ns, state)
        assert commands[k] == encode("/leader/command", k, s.dt_ns, cmd)


def test_clock_waits_for_ready_then_for_the_command_of_each_tick(models, ros):
    """The probe plays the complementary filter: the clock starts on its "ready", then goes tick by tick."""
    context, executor, probe, _ = ros
    args = ["--ros-args", "-p", "scenario:=es_nominal", "-p", "graph_nodes:=['clock', 'complementary_filter']"]
    clock = _add(ros, ClockNode(context=context, cli_args=args))
    ticks = _collect(probe, CLOCK_TOPIC)
    pub = probe.create_publisher(msg_class("ActuatorCommand"), "/follower/command", DATA_QOS)
    events = probe.create_publisher(msg_class("RunEvent"), EVENTS_TOPIC, EVENT_QOS)
    recorded = probe.create_publisher(msg_class("RunEvent"), RECORDED_PROGRESS_TOPIC, DATA_QOS)   # the recorder
    _wait_matched(executor, [pub, events, recorded])
    _spin_until(executor, lambda: False, timeout=0.5)
    assert ticks == []                                  # nobody said ready: no tick
    events.publish(encode_event(0, "complementary_filter", "ready"))
    assert _spin_until(executor, lambda: len(ticks) == 1)
    dt_ns = clock.dt_ns
    trim_cmd = Commands(0.0, 0.0, 0.0, 1.0e5, 0.0)
    for k in range(5):
        _spin_until(executor, lambda: False, timeout=0.2)
        assert len(ticks) == k + 1                      # tick k+1 is held back ...
        assert header_ns(ticks[k]) == k * dt_ns
        pub.publish(encode("/follower/command", k, dt_ns, trim_cmd))
        assert _spin_until(executor, lambda k=k: len(ticks) == k + 2)   # ... until command(k) is in


def test_private_rclpy_attributes_the_nodes_rely_on(ros):
    """nodes/base.py reads two attributes rclpy does not publish: a Node's given parameter overrides
    (``_parameter_overrides``) and its TimeSource (``_time_source``). A command-line use_sim_time:=false
    keeps the node on the wall clock, and one without it runs on sim time with no /clock subscription:
    if rclpy moves either attribute this fails here first."""
    context, executor, probe, _ = ros
    plain = _add(ros, Node("plain", context=context, cli_args=["--ros-args", "-p", "use_sim_time:=false"]))
    assert isinstance(plain._parameter_overrides, dict) and "use_sim_time" in plain._parameter_overrides
    assert callable(plain._time_source.detach_node)
    wall = _add(ros, LeaderNode(context=context, cli_args=[*ARGS, "-p", "use_sim_time:=false"]))
    assert wall.get_parameter("use_sim_time").value is False and wall.sim_clock is None
    sim = _add(ros, LeaderNode(context=context, cli_args=ARGS))
    assert sim.get_parameter("use_sim_time").value is True and sim.sim_clock is not None
    assert not [s for s in sim.subscriptions if s.topic_name == CLOCK_TOPIC]     # TimeSource detached


def test_a_node_runs_on_the_sim_time_of_the_tick_it_works_on(ros):
    """use_sim_time: each node's ROS clock reads the sim time of the tick it last worked on, with
    no /clock subscription of its own for it (only the turbulence node takes /clock, as data)."""
    from rosgraph_msgs.msg import Clock

    from fflight_ros.nodes.environment import TurbulenceNode
    context, executor, probe, _ = ros
    turbulence = _add(ros, TurbulenceNode(context=context, cli_args=ARGS))
    leader = _add(ros, LeaderNode(context=context, cli_args=ARGS))
    gusts = _collect(probe, "/leader/gust")
    clock = probe.create_publisher(Clock, CLOCK_TOPIC, DATA_QOS)
    assert _spin_until(executor, lambda: clock.get_subscription_count() == 1)
    _spin_until(executor, lambda: False, timeout=0.5)
    assert clock.get_subscription_count() == 1                 # no TimeSource subscriptions
    assert all(n.get_parameter("use_sim_time").value for n in (turbulence, leader))
    for k in range(4):
        msg = Clock()
        msg.clock.sec, msg.clock.nanosec = divmod(k * turbulence.dt_ns, 1_000_000_000)
        clock.publish(msg)
    assert _spin_until(executor, lambda: len(gusts) == 4)
    assert _spin_until(executor, lambda: leader.get_clock().now().nanoseconds == 3 * leader.dt_ns)
    assert turbulence.get_clock().now().nanoseconds == 3 * turbulence.dt_ns
