"""The leader node (aircraft and its own autopilot) and the follower node (aircraft in the wake)."""
from __future__ import annotations

from ..sim.components import FollowerInWake, LeaderWithAutopilot
from ..sim.standard import VIEWER_EVERY_TICKS
from .base import TickNode, entry_point

__all__ = ["LeaderNode", "FollowerNode", "leader_main", "follower_main"]


class LeaderNode(TickNode):
    """/leader/gust(k) -> /leader/state(k), /leader/command(k), and every tenth tick /leader/odom(k)
    (the state as nav_msgs/Odometry); integrates to k+1 once they are out."""

    NAME = "leader"

    def build(self, setup):
        self.leader = LeaderWithAutopilot(setup)

    def on_tick(self, k, gust):
        state, cmd = self.leader.report(k, gust)
        out = [("/leader/state", state), ("/leader/command", cmd)]
        return [*out, ("/leader/odom", state)] if k % VIEWER_EVERY_TICKS == 0 else out

    def after_tick(self, k):
        self.leader.integrate()


class FollowerNode(TickNode):
    """/leader/gust(k), /leader/state(k) -> /follower/state, separation, wake_loads, gust (k) and
    every tenth tick /follower/odom(k);
    /follower/command(k) integrates it to k+1 as soon as it arrives (while the clock, turbulence and
    the leader are still at work on tick k+1)."""

    NAME = "follower"

    def build(self, setup):
        self.follower = FollowerInWake(setup)

    def on_arrival(self, topic, k, obj):
        # command(k) is the end of tick k's chain, so the report of tick k is out before it comes
        if topic == "/follower/command":
            self.follower.integrate(obj)

    def on_tick(self, k, gust, leader, previous_command):
        r = self.follower.report(k, gust, leader)
        out = [("/follower/state", r.state), ("/follower/separation", (r.sep, r.eff, r.t_star)),
               ("/follower/wake_loads", (r.wake, r.state.lift_coefficient)), ("/follower/gust", r.gust)]
        return [*out, ("/follower/odom", r.state)] if k % VIEWER_EVERY_TICKS == 0 else out


leader_main = entry_point(LeaderNode)
follower_main = entry_point(FollowerNode)
