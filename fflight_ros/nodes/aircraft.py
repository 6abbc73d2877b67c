"""The leader node (aircraft and its own autopilot) and the follower node (aircraft in the wake)."""
from __future__ import annotations

from ..sim.components import FollowerSide, LeaderSide
from .base import TickNode, main_for

__all__ = ["LeaderNode", "FollowerNode", "leader_main", "follower_main"]


class LeaderNode(TickNode):
    """/leader/gust(k) -> /leader/state(k), /leader/command(k); then integrates to k+1."""

    def __init__(self, **kw):
        super().__init__("leader", **kw)
        self.leader = LeaderSide(self.setup)
        self.add_input("/leader/gust")
        self.publisher("/leader/state")
        self.publisher("/leader/command")
        self.listen_for_done()
        self.start_handshake()

    def on_tick(self, k, gust):
        state, cmd = self.leader.step(k, gust)
        return [("/leader/state", state), ("/leader/command", cmd)]


class FollowerNode(TickNode):
    """/leader/gust(k), /leader/state(k) -> /follower/state, separation, wake_loads, gust (k);
    /follower/command(k) integrates it to k+1 (done when tick k+1's inputs are in)."""

    def __init__(self, **kw):
        super().__init__("follower", **kw)
        self.follower = FollowerSide(self.setup)
        self.add_input("/leader/gust")
        self.add_input("/leader/state")
        self.add_input("/follower/command", shift=1)
        for topic in ("/follower/state", "/follower/separation", "/follower/wake_loads", "/follower/gust"):
            self.publisher(topic)
        self.listen_for_done()
        self.start_handshake()

    def on_tick(self, k, gust, leader, previous_command):
        if previous_command is not None:
            self.follower.integrate(previous_command)
        r = self.follower.report(k, gust, leader)
        return [("/follower/state", r.state), ("/follower/separation", (r.sep, r.eff, r.t_star)),
                ("/follower/wake_loads", (r.wake, r.state.lift_coefficient)), ("/follower/gust", r.gust)]


def leader_main(args=None) -> int:
    return main_for(LeaderNode, args=args)


def follower_main(args=None) -> int:
    return main_for(FollowerNode, args=args)
