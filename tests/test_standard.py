"""Standard messages for viewers (sim/standard.py): each aircraft's nav_msgs/Odometry and the
formation's visualization_msgs/MarkerArray, read back with rosbags and mcap_ros2 and checked against
the thesis' own topics of the same ticks (REP 103/105: ENU world, FLU bodies)."""
import math

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation

from fflight_ros.models.aircraft import State
from fflight_ros.models.separation import leader_track, separation
from fflight_ros.models.wake import vortex_lines
from fflight_ros.sim.report import read_topics
from fflight_ros.sim.standard import (
    VIEWER_EVERY_TICKS,
    MarkerPacker,
    MarkerScene,
    markers_message,
    odometry,
    odometry_message,
)

from runs import record

#: es_nominal with the leader's wake moved 0.2 b outboard and 0.1 b down at 6 s
SHIFTED = """description: "es_nominal, the wake moved at 6 s"
duration_s: 12.0
seed: 3
turbulence: light
initial: {xi_b: 10.0, eta_b: 2.0, zeta_b: -0.8}
commands:
  - {time_s: 0.0, xi_b: 10.0, eta_b: 1.45, zeta_b: -0.45}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10}
extremum_seeking: {enabled: true}
wake_shift: {time_s: 6.0, eta_b: 0.2, zeta_b: 0.1}
"""
_NED_ENU = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])


@pytest.fixture(scope="module")
def recording(tmp_path_factory, models):
    d = tmp_path_factory.mktemp("standard")
    scenario = d / "shifted.yaml"
    scenario.write_text(SHIFTED)
    path, stats = record(str(scenario), str(d / "shifted.mcap"), models=models)
    assert not stats["stopped"]
    return path


def _decoded(path, topic):
    """[(log time, message)] of ``topic`` through mcap_ros2 (the recording's own schema) and rosbags."""
    store = get_typestore(Stores.ROS2_KILTED)
    with open(path, "rb") as fh:
        reader = make_reader(fh, decoder_factories=[DecoderFactory()])
        out = [(m.log_time, decoded, store.deserialize_cdr(m.data, s.name))
               for s, _, m, decoded in reader.iter_decoded_messages(topics=[topic])]
    return out


def test_odometry_packs_the_bytes_rosbags_builds():
    rng = np.random.default_rng(7)
    for _ in range(20):
        state = State(*rng.normal(size=len(State._fields)) * 3.0)
        k = int(rng.integers(0, 10 ** 7))
        for aircraft in ("leader", "follower"):
            assert odometry(k, 20_000_000, state, aircraft) == odometry_message(k, 20_000_000, state, aircraft)


def test_markers_pack_the_bytes_rosbags_builds(models):
    """The packed MarkerArray equals the one rosbags builds and serialises, for any scene and stamp."""
    rng = np.random.default_rng(11)
    outline, width = rng.normal(size=(8, 3)) * 30.0, 2 * models.wake_geometry.mu * models.span
    packer = MarkerPacker(outline, width)
    for seeking in (True, False, True):
        scene = MarkerScene(tuple(rng.normal(size=7) * 1e3), tuple(rng.normal(size=7)), rng.normal(size=(6, 3)) * 1e4,
                            tuple(rng.normal(size=3)), tuple(rng.normal(size=3)), seeking)
        k = int(rng.integers(0, 10 ** 8))
        stamp = divmod(k * 20_000_000, 1_000_000_000)
        assert packer.pack(k, 20_000_000, scene) == markers_message([stamp] * 5, scene, outline, width)


def test_odometry_is_the_ned_state_in_enu_and_flu(recording):
    for aircraft in ("leader", "follower"):
        times, states = read_topics(recording, [f"/{aircraft}/state"])[f"/{aircraft}/state"]
        odom = _decoded(recording, f"/{aircraft}/odom")
        assert len(odom) == math.ceil(len(times) / VIEWER_EVERY_TICKS)
        for t_ns, a, b in odom:
            i = int(round(t_ns / 20_000_000))          # the tick (the recording starts at tick 0)
            assert i % VIEWER_EVERY_TICKS == 0 and t_ns == round(times[i] * 1e9)
            s = State(*(states[f][i] for f in State._fields))
            assert (a.header.frame_id, a.child_frame_id) == ("map", f"{aircraft}/base_link")
            assert (b.header.frame_id, b.child_frame_id) == ("map", f"{aircraft}/base_link")
            p, q = a.pose.pose.position, a.pose.pose.orientation
            assert np.allclose([p.x, p.y, p.z], [s.east_m, s.north_m, -s.down_m], rtol=0, atol=1e-9)
            frd_in_ned = Rotation.from_euler("ZYX", [s.psi_rad, s.theta_rad, s.phi_rad]).as_matrix()
            flu_in_enu = _NED_ENU @ frd_in_ned @ np.diag([1.0, -1.0, -1.0])
            assert np.allclose(Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix(), flu_in_enu, rtol=0, atol=1e-9)
            v, w = a.twist.twist.linear, a.twist.twist.angular
            assert np.allclose([v.x, v.y, v.z, w.x, w.y, w.z],
                               [s.u_m_s, -s.v_m_s, -s.w_m_s, s.p_rad_s, -s.q_rad_s, -s.r_rad_s], rtol=0, atol=1e-12)
            assert b.pose.pose.position.x == p.x and b.pose.pose.orientation.w == q.w


def _transform(t):
    """(translation (3,), rotation matrix (3, 3)) of a geometry_msgs/TransformStamped."""
    p, q = t.transform.translation, t.transform.rotation
    return np.array([p.x, p.y, p.z]), Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix()


def test_tf_carries_each_odometry_pose_at_its_stamp(recording):
    """For every Odometry message a /tf transform at the same stamp, with the same parent and child frames
    and the same pose (1e-9), and nothing else on /tf."""
    tf = {t_ns: b for t_ns, _, b in _decoded(recording, "/tf")}
    seen = 0
    for aircraft in ("leader", "follower"):
        for t_ns, _, odom in _decoded(recording, f"/{aircraft}/odom"):
            (match,) = [t for t in tf[t_ns].transforms if t.child_frame_id == odom.child_frame_id]
            assert match.header.frame_id == odom.header.frame_id
            assert (match.header.stamp.sec, match.header.stamp.nanosec) == (odom.header.stamp.sec,
                                                                            odom.header.stamp.nanosec)
            p, q = odom.pose.pose.position, odom.pose.pose.orientation
            position, rotation = _transform(match)
            assert np.allclose(position, [p.x, p.y, p.z], rtol=0, atol=1e-9)
            assert np.allclose(rotation, Rotation.from_quat([q.x, q.y, q.z, q.w]).as_matrix(), rtol=0, atol=1e-9)
            seen += 1
    assert seen == sum(len(m.transforms) for m in tf.values())


def test_tf_static_resolves_the_thesis_frames(recording):
    """/tf_static, recorded once at the first tick: map -> ned and each base_link -> base_link_frd, so that
    the tree turns each aircraft's NED position and FRD attitude (the thesis' /*/state, frame ``ned`` and
    ``*/base_link_frd``) into its pose in map: map<-ned x (the state) equals map<-base_link x base_link<-frd."""
    (static,) = _decoded(recording, "/tf_static")
    assert static[0] == 0
    links = {(t.header.frame_id, t.child_frame_id): _transform(t) for t in static[2].transforms}
    assert set(links) == {("map", "ned"), ("leader/base_link", "leader/base_link_frd"),
                          ("follower/base_link", "follower/base_link_frd")}
    ned_p, ned_r = links[("map", "ned")]
    tf = {t_ns: b for t_ns, _, b in _decoded(recording, "/tf")}
    for aircraft in ("leader", "follower"):
        times, states = read_topics(recording, [f"/{aircraft}/state"])[f"/{aircraft}/state"]
        frd_p, frd_r = links[(f"{aircraft}/base_link", f"{aircraft}/base_link_frd")]
        assert np.allclose(frd_p, 0.0)
        for t_ns, msg in tf.items():
            i = int(round(t_ns / 20_000_000))
            s = State(*(states[f][i] for f in State._fields))
            (body,) = [t for t in msg.transforms if t.child_frame_id == f"{aircraft}/base_link"]
            body_p, body_r = _transform(body)
            assert np.allclose(ned_p + ned_r @ [s.north_m, s.east_m, s.down_m], body_p, rtol=0, atol=1e-9)
            frd_in_ned = Rotation.from_euler("ZYX", [s.psi_rad, s.theta_rad, s.phi_rad]).as_matrix()
            assert np.allclose(ned_r @ frd_in_ned, body_r @ frd_r, rtol=0, atol=1e-9)


def test_markers_draw_the_wake_model_at_their_tick(recording, models):
    """The vortex lines of each marker message, taken back into the wake frame of the leader's state of
    that tick, are the model's horseshoe (moved once the wake shifts), as wide as its core."""
    span, mu = models.span, models.wake_geometry.mu
    data = read_topics(recording, ["/leader/state", "/follower/separation_command"])
    times, leader = data["/leader/state"]
    commands = data["/follower/separation_command"][1]
    markers = _decoded(recording, "/formation/markers")
    assert len(markers) == math.ceil(len(times) / VIEWER_EVERY_TICKS)
    for t_ns, a, b in markers:
        k = int(round(t_ns / 20_000_000))
        assert k % VIEWER_EVERY_TICKS == 0
        s = State(*(leader[f][k] for f in State._fields))
        by_ns = {m.ns: m for m in a.markers}
        assert set(by_ns) == {"leader", "follower", "wake", "command", "estimate"}
        assert [m.ns for m in b.markers] == [m.ns for m in a.markers]
        wake = by_ns["wake"]
        assert wake.header.frame_id == "map" and wake.scale.x == pytest.approx(2 * mu * span, rel=1e-12)
        ned = [_NED_ENU @ [p.x, p.y, p.z] for p in wake.points]
        track = leader_track(s, "ground")
        got = np.array([list(separation((s.north_m, s.east_m, s.down_m), track, p, span)) for p in ned])
        shift = (0.2, 0.1) if k * 0.02 >= 6.0 else (0.0, 0.0)
        assert np.allclose(got, np.reshape(vortex_lines(20.0, *shift), (-1, 3)), rtol=0, atol=1e-9), k
        c = by_ns["command"].pose.position
        sep = separation((s.north_m, s.east_m, s.down_m), track, _NED_ENU @ [c.x, c.y, c.z], span)
        want = [commands[f][k] for f in ("xi_b", "eta_b", "zeta_b")]
        assert np.allclose(list(sep), want, rtol=0, atol=1e-9), k
