"""The leader node (aircraft and its own autopilot) and the follower node (aircraft in the wake)."""
from __future__ import annotations

from ..sim.components import FollowerSide, LeaderSide
from .base import TickNode, entry_point

__all__ = ["LeaderNode", "FollowerNode", "leader_main", "follower_main"]


class LeaderNode(TickNode):
    """/leader/gust(k) -> /leader/state(k), /leader/command(k); then integrates to k+1."""

    NAME = "leader"

    def build(self, setup):
        self.leader = LeaderSide(setup)

    def on_tick(self, k, gust):
        state, cmd = self.leader.step(k, gust)
        return [("/leader/state", state), ("/leader/command", cmd)]


class FollowerNode(TickNode):
    """/leader/gust(k), /leader/state(k) -> /follower/state, separation, wake_loads, gust (k);
    /follower/command(k) integrates it to k+1 (done when tick k+1's inputs are in)."""

    NAME = "follower"

    def build(self, setup):
        self.follower = FollowerSide(setup)

    def on_tick(self, k, gust, leader, previous_command):
        if previous_command is not None:
            self.follower.integrate(previous_command)
        r = self.follower.report(k, gust, leader)
        return [("/follower/state", r.state), ("/follower/separation", (r.sep, r.eff, r.t_star)),
                ("/follower/wake_loads", (r.wake, r.state.lift_coefficient)), ("/follower/gust", r.gust)]


leader_main = entry_point(LeaderNode)
follower_main = entry_point(FollowerNode)
