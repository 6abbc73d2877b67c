"""Write docs/foxglove-layout.json: the Foxglove layout for a run (live, `fflight launch --foxglove`, or its
recording): a 3D panel of the formation and the wake markers in the run's world frame (map), the separations and
the ES estimate, and both aircraft's thrust. Built with foxglove-sdk's layouts module.

    .venv/bin/python scripts/foxglove_layout.py [OUT.json]
"""
import sys
from pathlib import Path

import foxglove.layouts as fl

from fflight_ros.sim.standard import MARKERS_TOPIC, WORLD_FRAME


def _plot(title: str, *series: tuple[str, str]) -> fl.PlotPanel:
    return fl.PlotPanel(title=title, config=fl.PlotConfig(
        paths=[fl.PlotSeries(value=path, label=label) for path, label in series], show_legend=True))


def layout() -> fl.Layout:
    """3D on the left; on the right the separations over the ES estimate, and the thrusts."""
    three_d = fl.ThreeDeePanel(title="formation", config=fl.ThreeDeeConfig(
        fixed_frame=WORLD_FRAME, follow_tf=WORLD_FRAME,
        topics={MARKERS_TOPIC: fl.BaseRendererRosMarkerTopicSettings(visible=True)}))
    separations = _plot("separation [b]", ("/follower/separation.eta_b", "eta"),
                        ("/follower/separation.zeta_b", "zeta"), ("/follower/es_status.eta_hat_b", "eta estimate"),
                        ("/follower/es_status.zeta_hat_b", "zeta estimate"))
    thrust = _plot("thrust [N]", ("/leader/command.thrust_n", "leader"), ("/follower/command.thrust_n", "follower"))
    plots = fl.SplitContainer(direction="column", items=[fl.SplitItem(content=separations),
                                                         fl.SplitItem(content=thrust)])
    return fl.Layout(content=fl.SplitContainer(direction="row", items=[
        fl.SplitItem(proportion=1, content=three_d), fl.SplitItem(proportion=1, content=plots)]))


if __name__ == "__main__":
    default = Path(__file__).resolve().parents[1] / "docs" / "foxglove-layout.json"
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else default
    out.write_text(layout().to_json() + "\n")
    print(f"wrote {out}")
