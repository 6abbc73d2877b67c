"""The recorder node: every topic, raw (never deserialized), into a rosbag2-layout MCAP file.

Messages are written with their header stamp (the tick's sim time) as log and publish
time, like ``ros2 bag record --use-sim-time``; ticks of the scenario's warm-up are
received (they count for the clock's window) but not written, as in-process. Every
ten ticks it tells the clock how far the recording is complete.
"""
from __future__ import annotations

import json
from pathlib import Path

from ..config import RecordingFailed
from ..sim.qos import offered_qos
from ..sim.recorder import McapRecorder
from ..sim.runner import run_metadata
from ..sim.topics import (
    CLOCK_TOPIC,
    EVENT_TYPE,
    EVENTS_TOPIC,
    RECORDED_PROGRESS_TOPIC,
    ROSOUT_TOPIC,
    ROSOUT_TYPE,
    SEQUENCE_TOPICS,
    TOPICS,
    decode_event,
    encode_event,
    header_ns,
    message_ns,
    topic_type,
)
from .base import EVENT_QOS, ROSOUT_QOS, FlightNode, entry_point, msg_class, offer, ros_name, run_parameter
from .graph import RECORDED_TOPICS, TICK_TOPICS

__all__ = ["RecorderNode", "recorder_main"]

#: how often [ticks] the recorder reports its progress to the clock
PROGRESS_EVERY_TICKS = 10

#: after "done", keep receiving this long [s] for messages still in flight (a stopped run)
DRAIN_S = 0.5


class RecorderNode(FlightNode):
    """Extra parameters: ``bag`` (the MCAP path, its folder must exist) and ``mode`` (written to metadata)."""

    def __init__(self, **kw):
        super().__init__("recorder", **kw)
        self.models, self.scenario, self.setup = self.load_setup()
        self.dt_ns = self.setup.dt_ns
        self.total_ticks = self.setup.warmup_ticks + self.setup.run_ticks
        bag = run_parameter(self, "bag", "", "the recording: an MCAP file, or a bag folder without the .mcap suffix")
        if not bag:
            from ..config import FflightError
            raise FflightError("parameter 'bag' (the MCAP file to write) is not set")
        mode = run_parameter(self, "mode", "lockstep", "the clock's pace, written to the recording's metadata")
        self.path = Path(bag)
        self.rec = McapRecorder(self.path)
        try:
            self._start(mode)
        except BaseException:
            # a Ctrl-C while the node starts: the process's clean-up never sees this node, so the
            # file it opened is finished here (a valid, empty recording)
            self.rec.close()
            raise

    def _start(self, mode: str) -> None:
        self.warmup_ns = self.setup.warmup_ticks * self.dt_ns
        self.counts = {t: 0 for t in RECORDED_TOPICS}
        self.complete = -1
        self.stopped = ""
        # each topic under the name the graph has for it (in the run's namespace, as ros2 bag records)
        self.names = {t: self.resolve_topic_name(ros_name(t)) for t in (*RECORDED_TOPICS, EVENTS_TOPIC)}
        for topic in RECORDED_TOPICS:
            self.rec.add_topic(self.names[topic], topic_type(topic), offered_qos(topic))
            self.raw_subscription(topic, self._writer(topic))
        # every node of the run publishes its events: one offer each
        self.rec.add_topic(self.names[EVENTS_TOPIC], EVENT_TYPE, offered_qos(EVENTS_TOPIC, len(self.graph_nodes)))
        self.raw_subscription(EVENTS_TOPIC, self._on_event, EVENT_QOS)
        # the log: held until the run starts, when every node's logger is known to the graph, then
        # registered with their offers; stamped with the sim time of the last /clock recorded
        self.sim_ns = 0
        self._log: list | None = []
        self.create_subscription(msg_class(ROSOUT_TYPE), ROSOUT_TOPIC, self._on_log, ROSOUT_QOS, raw=True)
        self.mode = f"distributed-{mode}"
        #: loggers of this run's nodes are named after their namespace: /f2/leader logs as f2.leader
        self._logger_prefix = self.get_namespace().strip("/").replace("/", ".") + "."
        #: node -> the parameters it said it runs with (its "parameters" event)
        self.parameters: dict = {}
        self.progress = self.publisher(RECORDED_PROGRESS_TOPIC)
        self._closing = None
        self.start_handshake()

    def _writer(self, topic: str):
        write, counts, warmup_ns, total = self.rec.write, self.counts, self.warmup_ns, self.total_ticks
        clock, name = topic == CLOCK_TOPIC, self.names[topic]
        stamp = header_ns if topic not in SEQUENCE_TOPICS else (lambda data: message_ns(topic, data))

        def on_message(data):
            t = stamp(data)
            if clock:
                self.sim_ns = max(self.sim_ns, t)
                self.set_sim_time(self.sim_ns)
            if t >= warmup_ns:
                write(name, t, data)
            n = counts[topic] = counts[topic] + 1
            if n % PROGRESS_EVERY_TICKS == 0 or n >= total:
                self._progress()
        return on_message

    def _progress(self) -> None:
        complete = min(self.counts[t] for t in TICK_TOPICS) - 1
        if complete > self.complete:
            self.complete = complete
            self.progress.publish(encode_event(complete, "recorder", "progress"))

    def _ours(self, data) -> bool:
        """A /rosout message from a node of this run's namespace (every one without a namespace)."""
        if self.get_namespace() == "/":
            return True
        from rclpy.serialization import deserialize_message
        return deserialize_message(data, msg_class(ROSOUT_TYPE)).name.startswith(self._logger_prefix)

    def _on_log(self, data) -> None:
        if self.rec is None or not self._ours(data):
            return
        if self._log is None:
            self.rec.write(ROSOUT_TOPIC, self.sim_ns, data)
        else:
            self._log.append((self.sim_ns, data))

    def _register_log(self) -> None:
        """Register /rosout with its publishers' offers as the graph reports them, write what was held."""
        if self._log is None:
            return
        try:
            ns = self.get_namespace()
            offers = [offer(info.qos_profile) for info in self.get_publishers_info_by_topic(ROSOUT_TOPIC)
                      if ns == "/" or info.node_namespace == ns or info.node_namespace.startswith(ns + "/")]
        except Exception:        # noqa: BLE001 - closing on Ctrl-C, the graph gone: the log without offers
            offers = []
        self.rec.add_topic(ROSOUT_TOPIC, ROSOUT_TYPE, offers)
        for t, data in self._log:
            self.rec.write(ROSOUT_TOPIC, t, data)
        self._log = None

    def _on_event(self, data) -> None:
        e = decode_event(data)
        self.rec.write(self.names[EVENTS_TOPIC], e.stamp_ns, data)
        if e.event == "parameters":
            self.parameters[e.node] = e.detail
        if e.event == "started":
            self._register_log()
        if e.event == "stopped" and not self.stopped:
            self.stopped = f"{e.node}: {e.detail}"
        if e.event == "done" and self._closing is None:
            self._closing = self.create_timer(DRAIN_S, self._close_after_drain, clock=self._steady)

    def _close_after_drain(self) -> None:
        self._closing.cancel()
        self.close()
        if not self.finished.done():
            self.finished.set_result(self.complete)

    def close(self) -> None:
        """Finalize the file (also on Ctrl-C): outcome metadata, rosbag2 record, summary."""
        if self.rec is None:
            return
        if not self.rec.failed:     # after a full disk no more messages: the file keeps its whole chunks
            self._register_log()
        ticks = max(0, min(self.counts[t] for t in TOPICS) - self.setup.warmup_ticks)
        es = json.loads(self.parameters.get("es_supervisor", "{}")).get("extremum_seeking.period_s")
        meta = run_metadata(self.models, self.scenario, self.mode, es)
        if self.get_namespace() != "/":
            meta["namespace"] = self.get_namespace()
        try:
            self.rec.add_metadata("fflight_outcome", {"stopped": self.stopped, "ticks": ticks})
            self.rec.add_metadata("fflight", meta)
            self.rec.add_metadata("fflight_parameters", dict(sorted(self.parameters.items())))
        except RecordingFailed:
            pass                    # a full disk: not even room for these (the failed write said so)
        self.rec.close()
        self.rec = None


recorder_main = entry_point(RecorderNode)
