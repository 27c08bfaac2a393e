"""walktune.walk_checks' smoothness figure: peak joint accelerations against MoCap at the same speed and
velocity jumps at segment boundaries, start and stop, on synthetic tracks with known motion and on the
shared CMU clips (skipped when ../shared/mocap/ is absent)."""

import os

import numpy as np
import pytest

from conftest import SHARED_MOCAP_DIR, SHARED_SKIP_MESSAGE
from walktune import walk_checks
from walktune.walk_checks import WalkCheckError, measure_smoothness, smoothness_failures

FPS = 30.0
# A skeleton of one joint per role: pelvis 0, head 1, then left and right hip, knee, ankle, toe,
# shoulder, elbow, wrist.
LIMBS = ("hip", "knee", "ankle", "toe", "shoulder", "elbow", "wrist")
ROLES = {"preset": "test", "pelvis": 0, "head": 1, "spine": [], "neck": [],
         "left": dict({k: 2 + i for i, k in enumerate(LIMBS)}, clavicle=-1),
         "right": dict({k: 9 + i for i, k in enumerate(LIMBS)}, clavicle=-1),
         "complete": True, "missing": []}
JOINTS = 16


def times(frames):
    return np.arange(frames) / FPS


def gliding(frames, speed=1.2):
    """Every joint moving along +y at `speed`, each at its own height: no acceleration anywhere."""
    t = times(frames)
    p = np.zeros((frames, JOINTS, 3))
    p[:, :, 1] = speed * t[:, None]
    p[:, :, 2] = np.linspace(0.05, 1.6, JOINTS)[None, :]
    return p


def footsteps(contacts, segments):
    return [{"foot": "LR"[k % 2], "contact_frame": f, "segment": s} for k, (f, s) in enumerate(zip(contacts, segments))]


def test_a_constant_acceleration_is_measured_exactly_per_role():
    frames = 40
    p = gliding(frames)
    t = times(frames)
    # Left knee accelerates sideways at 3 m/s^2, right wrist upwards at 7 m/s^2; the rest glides.
    p[:, ROLES["left"]["knee"], 0] += 0.5 * 3.0 * t ** 2
    p[:, ROLES["right"]["wrist"], 2] += 0.5 * 7.0 * t ** 2
    peaks = walk_checks.peak_accelerations(p, FPS, ROLES)
    assert set(peaks) == set(walk_checks.SMOOTHNESS_ROLES)
    assert peaks["knees"]["value"] == pytest.approx(3.0, rel=1e-9) and peaks["knees"]["joint"] == "left knee"
    assert peaks["wrists"]["value"] == pytest.approx(7.0, rel=1e-9) and peaks["wrists"]["joint"] == "right wrist"
    for role in ("pelvis", "hips", "ankles", "toes", "shoulders", "elbows", "head"):
        assert peaks[role]["value"] == pytest.approx(0.0, abs=1e-9), role


def test_a_sine_peaks_at_what_the_two_frame_difference_passes():
    # Pelvis bobbing 2.5 cm at 2 Hz: true peak A w^2; the filtered second difference passes
    # (sin(w dt) / (w dt))^2 of it, 94% at 2 Hz and 30 fps.
    frames, amplitude, omega = 90, 0.025, 2 * np.pi * 2.0
    p = gliding(frames)
    p[:, 0, 2] += amplitude * np.sin(omega * times(frames))
    peak = walk_checks.peak_accelerations(p, FPS, ROLES)["pelvis"]
    gain = (np.sin(omega / FPS) / (omega / FPS)) ** 2
    assert 0.94 < gain < 0.95
    # At the frame nearest a crest or trough of the bob (15 frames a period: none falls on one).
    crest = np.abs(np.sin(omega * times(frames)[2:-2])).max()
    assert abs(np.sin(omega * peak["frame"] / FPS)) == pytest.approx(crest)
    assert peak["value"] == pytest.approx(amplitude * omega ** 2 * gain * crest, rel=1e-9)


def test_walking_speed_ignores_sway_and_a_stop():
    frames = 150
    t = times(frames)
    pelvis = np.stack([0.03 * np.sin(np.pi * 1.8 * t), 1.3 * t, 0.9 + 0.02 * np.sin(2 * np.pi * 1.8 * t)], axis=1)
    assert walk_checks.walking_speed(pelvis, FPS) == pytest.approx(1.3, rel=0.01)
    # Standing still for the last 40 frames does not lower the pace walked.
    pelvis[110:] = pelvis[109]
    assert walk_checks.walking_speed(pelvis, FPS) == pytest.approx(1.3, rel=0.01)


def test_a_kink_at_a_segment_boundary_is_a_velocity_jump_of_its_size():
    frames, boundary, jump = 120, 61, 0.7
    p = gliding(frames, speed=1.0)
    t = times(frames)
    # From the boundary on, the pelvis and the head also move sideways at 0.7 m/s (a kink).
    for joint in (0, 1):
        p[:, joint, 0] = np.where(t >= boundary / FPS, jump * (t - boundary / FPS), 0.0)
    contacts = [0, 0, 17, 34, 44, 61, 78, 95, 112]
    result = {"frame_count": frames, "footsteps": footsteps(contacts, [0, 0, 0, 0, 0, 1, 1, 1, 1])}
    metrics = measure_smoothness(p, FPS, ROLES, result)
    start, segment, stop = metrics["velocity_jumps"]
    assert [w["event"] for w in (start, segment, stop)] == ["start", "segment 1", "stop"]
    assert segment["segment"] == 1 and segment["frames"] == [44, 78]
    assert segment["per_role"]["pelvis"]["value"] == pytest.approx(jump, rel=1e-9)
    assert segment["per_role"]["pelvis"]["frame"] in (boundary - 1, boundary)
    assert segment["per_role"]["knees"]["value"] == pytest.approx(0.0, abs=1e-9)
    # Held still before frame 0 and after the last: the walk starts and stops at 1 m/s (and the
    # pelvis at 1.22 m/s at the end), jumps of that size.
    assert start["frames"] == [0, 34] and start["value"] == pytest.approx(1.0, rel=1e-9)
    assert start["frame"] == 0
    assert stop["frames"] == [78, frames - 1]
    assert stop["value"] == pytest.approx(np.hypot(1.0, jump), rel=1e-9)
    assert metrics["largest_velocity_jump"] is stop
    # The pace walked: the median second's, between the 1 m/s before the kink and the 1.22 m/s after.
    assert 1.0 < metrics["speed_mps"] < np.hypot(1.0, jump)


def test_a_kink_between_frames_still_counts_fully_and_smooth_motion_not_at_all():
    frames = 90
    t = times(frames)
    for offset in (0.0, 0.25, 0.5, 0.9):
        kink = (45 + offset) / FPS
        p = gliding(frames)
        # A smooth 2 Hz bob on every joint, 6 m/s^2 at its peak, and a 0.4 m/s kink on the left ankle.
        p[:, :, 2] += 0.038 * np.sin(2 * np.pi * 2.0 * t)[:, None]
        p[:, ROLES["left"]["ankle"], 0] += np.where(t >= kink, 0.4 * (t - kink), 0.0)
        jumps = walk_checks.velocity_jumps(p, FPS)[8:-8]
        assert jumps[:, ROLES["left"]["ankle"]].max() == pytest.approx(0.4, rel=0.01), offset
        assert np.delete(jumps, ROLES["left"]["ankle"], axis=1).max() < 0.03, offset


def reference_entry(name, speed, scale):
    return {"clip": name, "speed_mps": speed,
            "peak_acceleration_mps2": {role: scale * (1 + k) for k, role in enumerate(walk_checks.SMOOTHNESS_ROLES)},
            "velocity_jump_mps": {role: 0.5 * scale for role in walk_checks.SMOOTHNESS_ROLES}}


def test_the_ratio_is_against_the_median_of_the_clips_nearest_in_speed():
    frames = 60
    p = gliding(frames, speed=1.2)
    p[:, 0, 2] += 0.5 * 9.0 * times(frames) ** 2  # pelvis 9 m/s^2 upwards
    reference = [reference_entry("slow", 0.6, 100.0), reference_entry("a", 1.1, 2.0),
                 reference_entry("b", 1.25, 3.0), reference_entry("c", 1.4, 4.0), reference_entry("fast", 1.9, 100.0)]
    metrics = measure_smoothness(p, FPS, ROLES, reference=reference, nearest=3)
    near = metrics["reference"]
    assert near["nearest"] == 3 and [c["clip"] for c in near["clips"]] == ["b", "a", "c"]
    assert metrics["speed_mps"] == pytest.approx(1.2, rel=1e-6)
    assert near["largest_speed_difference_mps"] == pytest.approx(0.2, rel=1e-6)
    assert near["peak_acceleration_mps2"]["pelvis"] == pytest.approx(3.0)
    assert metrics["acceleration_ratio"]["pelvis"] == pytest.approx(3.0)
    assert metrics["acceleration_ratio"]["knees"] == pytest.approx(0.0, abs=1e-9)
    assert metrics["worst_ratio"] == {"role": "pelvis", "value": pytest.approx(3.0), "segment": None,
                                      "frames": [0, frames - 1]}
    assert len(metrics["parts"]) == 1 and metrics["parts"][0]["reference"] == near
    lines = smoothness_failures(metrics)
    assert len(lines) == 3 and lines[0].startswith("pelvis: peak acceleration 9.0 m/s^2 (pelvis, frame")
    assert "3.00x MoCap's 3.0 at 1.20 m/s (limit 1.5x)" in lines[0]
    assert lines[1].startswith("start") and lines[2].startswith("stop")
    # It stops from 18 m/s upwards.
    assert smoothness_failures(metrics, {"acceleration_ratio": 3.5, "velocity_jump_mps": 18.5}) == []


def test_each_segment_is_compared_with_mocap_at_its_own_pace():
    # 0.6 m/s for 60 frames, then 1.4 m/s; the right wrist accelerates at 4 m/s^2 in the slow part and at
    # 6 m/s^2 in the fast one. Slow MoCap has 2 m/s^2 at the wrists, fast MoCap 6: the slow part is the
    # one that is twice its MoCap, although its peak is the smaller.
    frames, cut = 120, 60
    t = times(frames)
    p = gliding(frames)
    # The pace changes smoothly over frames 50-70 (about 2 m/s^2 at most, on every joint).
    ramp = np.clip((np.arange(frames) - 50) / 20.0, 0.0, 1.0)
    speed = 0.6 + 0.8 * ramp * ramp * (3 - 2 * ramp)
    p[:, :, 1] = (np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]))]) / FPS)[:, None]
    wrist = ROLES["right"]["wrist"]
    # Sideways, piecewise constant accelerations with the velocity continuous: 4 m/s^2 over frames
    # 10-40, none from 40 to 80, 6 m/s^2 over 80-110 (exactly what the second difference measures).
    accel = np.zeros(frames)
    accel[10:40], accel[80:110] = 4.0, 6.0
    dt = 1.0 / FPS
    x = np.zeros(frames)
    v = 0.0
    for f in range(1, frames):
        x[f] = x[f - 1] + v * dt + 0.5 * accel[f - 1] * dt * dt
        v += accel[f - 1] * dt
    p[:, wrist, 0] += x
    def entry(name, speed, wrists):
        peaks = {role: 1.0 for role in walk_checks.SMOOTHNESS_ROLES}
        peaks["wrists"] = wrists
        return {"clip": name, "speed_mps": speed, "peak_acceleration_mps2": peaks,
                "velocity_jump_mps": {role: 0.5 for role in walk_checks.SMOOTHNESS_ROLES}}
    reference = [entry("slow", 0.6, 2.0), entry("fast", 1.4, 6.0)]
    contacts = [0, 0, 20, 40, 60, 80, 100]
    result = {"frame_count": frames, "footsteps": footsteps(contacts, [0, 0, 0, 0, 1, 1, 1])}
    metrics = measure_smoothness(p, FPS, ROLES, result, reference=reference, nearest=1)
    slow, fast = metrics["parts"]
    assert (slow["segment"], slow["frames"], fast["segment"], fast["frames"]) == (0, [0, 59], 1, [60, 119])
    assert slow["speed_mps"] == pytest.approx(0.6, rel=0.1) and fast["speed_mps"] == pytest.approx(1.4, rel=0.1)
    assert [c["clip"] for c in slow["reference"]["clips"]] == ["slow"]
    assert [c["clip"] for c in fast["reference"]["clips"]] == ["fast"]
    assert slow["acceleration_ratio"]["wrists"] == pytest.approx(2.0, rel=1e-6)
    assert fast["acceleration_ratio"]["wrists"] == pytest.approx(1.0, rel=1e-6)
    assert metrics["acceleration_ratio"]["wrists"] == pytest.approx(2.0, rel=1e-6)
    assert metrics["worst_ratio"]["segment"] == 0 and metrics["worst_ratio"]["role"] == "wrists"
    # The peak over the whole walk is the fast part's; its frame lies in that part.
    assert metrics["peak_acceleration_mps2"]["wrists"]["value"] == pytest.approx(6.0, rel=1e-6)
    assert fast["peak_acceleration_mps2"]["wrists"]["frame"] >= 60
    lines = smoothness_failures(metrics)
    assert any(line.startswith("wrists: peak acceleration 4.0 m/s^2") and "at 0.60 m/s" in line for line in lines)


def test_without_a_walk_result_the_start_and_stop_are_the_first_and_last_second():
    metrics = measure_smoothness(gliding(100, speed=0.8), FPS, ROLES)
    start, stop = metrics["velocity_jumps"]
    assert (start["event"], start["frames"], stop["event"], stop["frames"]) == ("start", [0, 30], "stop", [69, 99])
    assert start["value"] == pytest.approx(0.8) and stop["value"] == pytest.approx(0.8)
    assert metrics["reference"] is None and metrics["acceleration_ratio"] == {} and metrics["worst_ratio"] is None


def test_roles_a_rig_lacks_are_left_out():
    roles = dict(ROLES, head=-1, left=dict(ROLES["left"], wrist=-1), right=dict(ROLES["right"], wrist=-1))
    peaks = walk_checks.peak_accelerations(gliding(20), FPS, roles)
    assert "head" not in peaks and "wrists" not in peaks and "elbows" in peaks


@pytest.mark.parametrize("call, message", [
    (lambda p, r: measure_smoothness(p[:, :, :2], FPS, ROLES), r"positions: expected shape \(frames, joints, 3\)"),
    (lambda p, r: measure_smoothness(p[:4], FPS, ROLES), r"positions: 4 frames; at least 5"),
    (lambda p, r: measure_smoothness(np.where(p > 1.5, np.nan, p), FPS, ROLES), r"positions: holds NaN"),
    (lambda p, r: measure_smoothness(p, 0.0, ROLES), r"fps: expected a positive frame rate"),
    (lambda p, r: measure_smoothness(p, FPS, dict(ROLES, pelvis=99)), r"roles\['pelvis'\]: joint 99 is outside"),
    (lambda p, r: measure_smoothness(p, FPS, dict(ROLES, left={})), r"roles\['left'\]\['hip'\]: missing"),
    (lambda p, r: measure_smoothness(p, FPS, dict(ROLES, pelvis=-1)), r"roles\['pelvis'\]: the role map has no"),
    (lambda p, r: measure_smoothness(p, FPS, ROLES, dict(r, frame_count=500)),
     r"positions: 60 frames, the walk has 500"),
    (lambda p, r: measure_smoothness(p, FPS, ROLES, dict(r, footsteps=[{"contact_frame": 70, "segment": 0}])),
     r"result\['footsteps'\]\[0\]\['contact_frame'\]: expected a frame in 0-59"),
    (lambda p, r: measure_smoothness(p, FPS, ROLES, dict(r, footsteps=[{"contact_frame": 3, "segment": "x"}])),
     r"result\['footsteps'\]\[0\]\['segment'\]"),
    (lambda p, r: measure_smoothness(p, FPS, ROLES, r, reference=[{"speed_mps": -1}]),
     r"reference\[0\]\['speed_mps'\]: expected a speed"),
    (lambda p, r: measure_smoothness(p, FPS, ROLES, r, reference=[reference_entry("a", 1.0, 1.0)], nearest=0),
     r"nearest: expected a positive number"),
    (lambda p, r: measure_smoothness(p, FPS, ROLES, scale=-2.0), r"scale: expected a positive number"),
    (lambda p, r: walk_checks.mocap_reference(os.path.join(os.path.dirname(__file__), "no such folder"), FPS),
     r"reference folder .*: not a folder"),
])
def test_bad_inputs_name_the_field(call, message):
    result = {"frame_count": 60, "footsteps": footsteps([0, 0, 20, 40], [0, 0, 0, 1])}
    with pytest.raises(WalkCheckError, match=message):
        call(gliding(60), result)


def test_a_folder_without_clips_is_refused(tmp_path):
    (tmp_path / "notes.txt").write_text("no clips here")
    with pytest.raises(WalkCheckError, match=r"reference folder .*: holds no \.bvh clip"):
        walk_checks.mocap_reference(str(tmp_path), FPS)


@pytest.fixture(scope="module")
def shared_reference():
    if not os.path.isdir(SHARED_MOCAP_DIR):
        pytest.skip(SHARED_SKIP_MESSAGE)
    return walk_checks.mocap_reference(SHARED_MOCAP_DIR, FPS)


def test_the_mocap_reference_measures_every_shared_clip(shared_reference, native):
    names = sorted(n for n in os.listdir(SHARED_MOCAP_DIR) if n.endswith(".bvh"))
    assert [e["clip"] for e in shared_reference] == names
    for entry in shared_reference:
        clip = native.import_clip(native.read_bvh(os.path.join(SHARED_MOCAP_DIR, entry["clip"])))
        gait = native.analyze_gait(clip)
        # 30 fps frames over the clip's motion (after its T-pose frame).
        seconds = (clip.frame_count - 1 - gait["first_frame"]) / clip.fps
        assert entry["frames"] == int(np.floor(seconds * FPS + 1e-6)) + 1, entry["clip"]
        assert set(entry["peak_acceleration_mps2"]) == set(walk_checks.SMOOTHNESS_ROLES)
        # The gait analysis' speed is the pelvis's whole path, sway included, at the capture's rate;
        # on the straight flat walks the pace walked is within 6% of it.
        if "uneven" not in entry["clip"] and "143" not in entry["clip"]:
            assert entry["speed_mps"] == pytest.approx(gait["speed_mps"], rel=0.06), entry["clip"]
        # What a walk's pelvis does: about half a g at its peak (a capture glitch at most three times that).
        assert 2.0 < entry["peak_acceleration_mps2"]["pelvis"] < 16.0, entry
        # The feet accelerate most, at lift-off and landing.
        assert entry["peak_acceleration_mps2"]["ankles"] > entry["peak_acceleration_mps2"]["pelvis"], entry


def test_a_shared_clip_measured_as_a_walk_is_its_own_reference(shared_reference, native):
    # The same reader, FK, resampling and differencing on both sides: against its own clip alone the
    # ratio is exactly 1 for every role.
    name = "cmu_07_03_walk.bvh"
    clip = native.import_clip(native.read_bvh(os.path.join(SHARED_MOCAP_DIR, name)))
    gait = native.analyze_gait(clip)
    positions = clip.model_positions()[gait["first_frame"]:][::4]  # 120 fps: every fourth frame is 30 fps.
    assert clip.fps == pytest.approx(120.0, rel=1e-5)
    metrics = measure_smoothness(positions, FPS, gait["roles"], reference=shared_reference, nearest=1)
    assert metrics["reference"]["clips"][0]["clip"] == name
    assert metrics["reference"]["largest_speed_difference_mps"] == pytest.approx(0.0, abs=1e-3)
    for role, ratio in metrics["acceleration_ratio"].items():
        assert ratio == pytest.approx(1.0, rel=2e-3), role
    near = measure_smoothness(positions, FPS, gait["roles"], reference=shared_reference)
    assert near["reference"]["nearest"] == walk_checks.NEAREST_CLIPS
    assert near["reference"]["largest_speed_difference_mps"] < 0.2
