"""Recordings read back by their own tools: MCAP with the ``mcap`` reader (and Protobuf decoding
by ``mcap-protobuf-support`` and Rerun), ``.rrd`` with Rerun's ``RrdReader``; values against
the Trace the loop returned, poses against ``mujoco.mj_kinematics``."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import mujoco
import numpy as np
import pytest
import rerun.chunk
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory
from scipy.spatial.transform import Rotation

from mrrsim.config import load_experiment
from mrrsim.experiment import run_suite
from mrrsim.experiment.recording import SuiteRecorder, recording_stem
from mrrsim.robot import link_frames
from mrrsim.record.reader import read_run
from mrrsim.resources import configs_dir
from mrrsim.robot import RobotReadout

PAPER = configs_dir() / "paper_handtuned.yaml"
TESTS = Path(__file__).resolve().parents[1]
TRACE_FIELDS = ("t", "q", "qd", "q_meas", "q_d", "qd_d", "tau", "tau_cmd", "tau_d")
#: The law's parts each paper controller reports: PD only its own, fixed fuzzy no Θ, varying all.
_FIXED = ("u_pd", "u_fuzzy", "f_lower", "f_upper", "e_n", "e_dot_n")
_PARTS = {
    "PD": ("u_pd",),
    "T1 fixed": _FIXED,
    "IT2 fixed": _FIXED,
    "T1 varying": _FIXED + ("r", "theta"),
    "IT2 varying": _FIXED + ("r", "theta"),
}


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """The paper suite for 1.5 s, recorded by every sink in blocks of 37 ticks (so blocks end
    mid-second) with link poses every 2nd tick."""
    directory = tmp_path_factory.mktemp("run")
    config = load_experiment(
        PAPER, ["sim.duration=1.5", "record.pose_decimation=2", "record.sinks=[mcap,rerun,parquet]"]
    )
    recorder = SuiteRecorder(directory, config)
    results = run_suite(config, progress=False, on_block=recorder, block_ticks=37)
    recorder.close(complete=True)
    return config, results, directory


def _kinematics(model, q):
    """World positions and wxyz quaternions of the joints' bodies at angles q, by MuJoCo."""
    robot, data = RobotReadout.from_model(model), mujoco.MjData(model)
    bodies = [model.jnt_bodyid[j.joint_id] for j in robot.joints]
    pos, quat = [], []
    for angles in q:
        data.qpos[[j.qpos_adr for j in robot.joints]] = angles
        mujoco.mj_kinematics(model, data)
        pos.append(data.xpos[bodies].copy())
        quat.append(data.xquat[bodies].copy())
    return np.array(pos), np.array(quat)


def _models(config, results):
    from mrrsim.experiment.suite import plan

    _, batches = plan(config)
    by_key = {}
    for batch in batches:
        for model, (r, c) in zip(batch.models, batch.pairs):
            by_key[config.robots[r], config.controllers[c].name] = model
    return [by_key[r.robot, r.controller] for r in results]


def test_every_mcap_has_its_channels_counts_and_the_traces_values(recorded):
    config, results, directory = recorded
    for result in results:
        trace, path = result.trace, Path(f"{recording_stem(directory, result.robot, result.controller)}.mcap")
        n = len(trace)
        with path.open("rb") as stream:
            reader = make_reader(stream)
            summary = reader.get_summary()
            topics = {c.id: c.topic for c in summary.channels.values()}
            counts = {topics[i]: k for i, k in summary.statistics.channel_message_counts.items()}
            assert counts == {
                "/joint_state": n,
                "/control": n,
                "/controller": n,
                "/tf": math.ceil(n / 2),
                "/scene": 1,
            }
            schemas = {c.topic: summary.schemas[c.schema_id] for c in summary.channels.values()}
            assert schemas["/tf"].name == "foxglove.FrameTransforms" and schemas["/tf"].encoding == "protobuf"
            for topic in ("/joint_state", "/control", "/controller"):
                assert schemas[topic].encoding == "jsonschema"
                schema = json.loads(schemas[topic].data)
                assert schema["type"] == "object" and "properties" in schema
            assert {c.compression for c in summary.chunk_indexes} == {"zstd"}
            messages = {t: [] for t in ("/joint_state", "/control", "/controller")}
            for _, channel, message in reader.iter_messages(topics=list(messages)):
                messages[channel.topic].append((message.log_time, json.loads(message.data)))
        state = messages["/joint_state"]
        assert [stamp for stamp, _ in state] == [round(t * 1e9) for t in trace.t]
        for name in ("t", "q", "qd", "q_meas", "q_d", "qd_d", "e", "e_dot"):
            np.testing.assert_array_equal(np.array([m[name] for _, m in state]), getattr(trace, name), err_msg=name)
        control = [m for _, m in messages["/control"]]
        parts = _PARTS[result.controller]
        for name in ("tau", "tau_cmd", "tau_d", *(p for p in parts if p.startswith("u_"))):
            want = getattr(trace, name) if name.startswith("tau") else trace.controller[name]
            np.testing.assert_array_equal(np.array([m[name] for m in control]), want, err_msg=name)
        internals = [m for _, m in messages["/controller"]]
        assert set(control[0]) | set(internals[0]) >= set(parts)
        assert not {"u_fuzzy", "f_lower", "theta"} - set(parts) & (set(control[0]) | set(internals[0]))
        for name in ("e", "qd_est", *(p for p in parts if not p.startswith("u_"))):
            recorded_values = np.array([_plain(m[name]) for m in internals])
            np.testing.assert_array_equal(recorded_values, trace.controller[name], err_msg=name)
        if "theta" in parts:  # per joint an object holding its vector: [{"values": [18 numbers]}, …]
            assert [list(v) for v in internals[0]["theta"]] == [["values"], ["values"]]
            assert np.array([_plain(m["theta"]) for m in internals]).shape == (n, 2, 18)


def _plain(value):
    """A per-joint vector as recorded ([{"values": [...]}, ...]) as nested lists; others as they are."""
    return [item["values"] for item in value] if isinstance(value, list) and isinstance(value[0], dict) else value


def test_frame_transforms_decode_in_protobuf_and_in_rerun_and_match_mujoco(recorded):
    config, results, directory = recorded
    models = _models(config, results)
    for result, model in list(zip(results, models))[::4]:  # both robots, several controllers
        path = Path(f"{recording_stem(directory, result.robot, result.controller)}.mcap")
        q = result.trace.q[::2]  # pose_decimation = 2
        want_pos, want_quat = _kinematics(model, q)
        with path.open("rb") as stream:
            reader = make_reader(stream, decoder_factories=[DecoderFactory()])
            decoded = [(m.log_time, d) for _, _, m, d in reader.iter_decoded_messages(topics=["/tf"])]
        assert len(decoded) == len(q)  # one message per pose time, with every link's transform
        local = []
        for k, (stamp, message) in enumerate(decoded):
            world = {"world": (np.zeros(3), Rotation.identity())}
            assert stamp == round(result.trace.t[2 * k] * 1e9) and len(message.transforms) == 2
            for link, tf in enumerate(message.transforms):  # a chain: joint1 hangs from the world, joint2 from joint1
                assert (tf.parent_frame_id, tf.child_frame_id) == (["world", "joint1"][link], f"joint{link + 1}")
                assert tf.timestamp.seconds * 10**9 + tf.timestamp.nanos == stamp
                offset = np.array([tf.translation.x, tf.translation.y, tf.translation.z])
                r = tf.rotation
                parent_pos, parent_rot = world[tf.parent_frame_id]
                rot = parent_rot * Rotation.from_quat([r.x, r.y, r.z, r.w])  # composed by SciPy
                world[tf.child_frame_id] = (parent_pos + parent_rot.apply(offset), rot)
                np.testing.assert_allclose(world[tf.child_frame_id][0], want_pos[k, link], atol=1e-12)
                got = rot.as_quat()[[3, 0, 1, 2]]
                np.testing.assert_allclose(got * np.sign(got @ want_quat[k, link]), want_quat[k, link], atol=1e-12)
                local.append(offset)
        # Rerun's own MCAP import turns them into Transform3D.
        store = rerun.chunk.McapReader(path).stream().collect()
        chunks = [c.to_record_batch() for c in store.stream() if c.entity_path == "/tf" and c.num_rows > 1]
        assert chunks and "Transform3D:translation" in chunks[0].schema.names
        translations = np.concatenate(
            [np.array(b.column("Transform3D:translation").to_pylist()).reshape(-1, 3) for b in chunks]
        )
        assert len(translations) == 2 * len(q)
        np.testing.assert_allclose(translations, np.array(local), atol=1e-6)


def test_the_scene_update_holds_every_geom_where_mujoco_puts_it(recorded):
    """/scene, decoded by Protobuf: per MuJoCo geom type the right primitives (a capsule is a
    cylinder and two spheres), each entity on a link frame; composed with the first /tf chain (by
    SciPy), every cube's and cylinder's centre is a geom centre of mj_kinematics at the first tick."""
    config, results, directory = recorded
    models = _models(config, results)
    for result, model in list(zip(results, models))[::5]:  # one run per robot
        path = Path(f"{recording_stem(directory, result.robot, result.controller)}.mcap")
        with path.open("rb") as stream:
            reader = make_reader(stream, decoder_factories=[DecoderFactory()])
            (scene,) = [d for _, _, _, d in reader.iter_decoded_messages(topics=["/scene"])]
            (first,) = [d.transforms for _, _, m, d in reader.iter_decoded_messages(topics=["/tf"]) if m.log_time == 0]
        kinds = mujoco.mjtGeom
        types = list(model.geom_type)
        count = types.count
        got = {k: sum(len(getattr(e, k)) for e in scene.entities) for k in ("cubes", "cylinders", "spheres")}
        capsules = count(kinds.mjGEOM_CAPSULE)
        assert got == {
            "cubes": count(kinds.mjGEOM_BOX),
            "cylinders": count(kinds.mjGEOM_CYLINDER) + capsules,
            "spheres": count(kinds.mjGEOM_SPHERE) + count(kinds.mjGEOM_ELLIPSOID) + 2 * capsules,
        }
        assert sum(got.values()) >= len(types) and all(e.frame_locked for e in scene.entities)
        world = {"world": (np.zeros(3), Rotation.identity())}
        for tf in first:
            parent_pos, parent_rot = world[tf.parent_frame_id]
            r, v = tf.rotation, tf.translation
            world[tf.child_frame_id] = (
                parent_pos + parent_rot.apply([v.x, v.y, v.z]),
                parent_rot * Rotation.from_quat([r.x, r.y, r.z, r.w]),
            )
        data = mujoco.MjData(model)
        robot = RobotReadout.from_model(model)
        data.qpos[[j.qpos_adr for j in robot.joints]] = result.trace.q[0]
        mujoco.mj_kinematics(model, data)
        for entity in scene.entities:
            frame_pos, frame_rot = world[entity.frame_id]
            for primitive in [*entity.cubes, *entity.cylinders]:
                p = primitive.pose.position
                centre = frame_pos + frame_rot.apply([p.x, p.y, p.z])
                assert np.min(np.linalg.norm(data.geom_xpos - centre, axis=1)) < 1e-9, entity.id


def test_every_mcap_read_in_file_order_is_in_log_time_order_and_its_chunks_do_not_overlap(recorded):
    """The order a streaming reader (Foxglove, ``mcap doctor``) sees: the messages in file order,
    every channel interleaved, never go back in time, and so the chunks' time ranges follow on."""
    _, _, directory = recorded
    for path in sorted(directory.glob("*.mcap")):
        with path.open("rb") as f:
            reader = make_reader(f)
            times = [m.log_time for _, _, m in reader.iter_messages(log_time_order=False)]
            chunks = sorted(reader.get_summary().chunk_indexes, key=lambda c: c.chunk_start_offset)
        assert len(times) > 300 and np.all(np.diff(times) >= 0), path.name
        assert all(a.message_end_time <= b.message_start_time for a, b in zip(chunks, chunks[1:]))


def test_every_json_channel_passes_foxglove_rules_and_the_docs_paths_name_numbers(recorded):
    """Each channel's JSON Schema is of the subset Foxglove parses (the rules refuse the nested
    arrays mrrsim wrote before), and each Plot path the docs show (the recording guide, getting
    started) is valid Foxglove syntax and names a number in a recorded message of the IT2 varying run."""
    import re

    from foxglove_rules import PATH, resolve, schema_errors

    _, _, directory = recorded
    nested = {"type": "array", "items": {"type": "array", "items": {"type": "number"}}}
    assert schema_errors({"type": "object", "properties": {"f_lower": nested}}) == [
        'Unsupported type "array" for array item f_lower'
    ]
    for path in sorted(directory.glob("*.mcap")):
        with path.open("rb") as f:
            schemas = make_reader(f).get_summary().schemas.values()
        json_schemas = [json.loads(s.data) for s in schemas if s.encoding == "jsonschema"]
        assert len(json_schemas) == 3 and all(schema_errors(s) == [] for s in json_schemas), path.name
    docs = TESTS.parent / "docs"
    text = (docs / "guide" / "recording.md").read_text() + (docs / "getting-started.md").read_text()
    paths = re.findall(r"`(/(?:joint_state|control|controller)\.[^`]+)`", text)
    assert "/controller.theta[0].values[4]" in paths and not PATH.match("/controller.theta[0][4]")
    with next(directory.glob("parallel__it2_varying.mcap")).open("rb") as f:
        first = {}
        for _, channel, message in make_reader(f).iter_messages(topics=["/joint_state", "/control", "/controller"]):
            first.setdefault(channel.topic, json.loads(message.data))
    for path in paths:
        assert isinstance(resolve(path, first), float), path


def test_a_recording_cut_at_any_byte_of_a_chunk_and_its_indexes_reads_to_the_cut(recorded, tmp_path):
    """Cut at every byte from just before the first chunk's end through its message indexes (where
    a disk that fills mid-write leaves a file): the stream reader yields the whole records before
    the cut and says where it was torn, never an error; ``mrrsim recover`` rewrites a few of them."""
    from mrrsim.record.mcap_stream import McapStream
    from mrrsim.record.recover import recover_mcap

    _, results, directory = recorded
    path = Path(f"{recording_stem(directory, results[0].robot, results[0].controller)}.mcap")
    data = path.read_bytes()
    with path.open("rb") as stream:
        first = min(make_reader(stream).get_summary().chunk_indexes, key=lambda c: c.chunk_start_offset)
    end = first.chunk_start_offset + first.chunk_length
    cuts = range(end - 16, end + first.message_index_length + 16)
    for cut in cuts:
        torn = tmp_path / "torn.mcap"
        torn.write_bytes(data[:cut])
        reader = McapStream(torn)
        records = list(reader)
        assert records and reader.torn and not reader.intact, cut
    for cut in cuts[:: max(1, len(cuts) // 4)]:
        torn = tmp_path / f"recover{cut}.mcap"
        torn.write_bytes(data[:cut])
        recover_mcap(torn)
        with torn.open("rb") as stream:
            assert make_reader(stream).get_summary() is not None


def test_the_foxglove_layout_plots_recorded_numbers_per_joint_and_the_3d_panel_the_robot(recorded):
    """The run directory's foxglove_layout.json (also shipped as docs/foxglove_layout.json): each
    panel in its tree once; every Plot path valid Foxglove syntax naming a number in the IT2 varying
    run's messages; per joint, q against q_d, e and τ; the 3D panel on recorded topics, following
    the frame the /tf chain starts from, looking at the first joint, the frames' labels and axes
    hidden."""
    from foxglove_rules import PATH, resolve

    _, _, directory = recorded
    text = (directory / "foxglove_layout.json").read_text()
    assert text == (TESTS.parent / "docs" / "foxglove_layout.json").read_text(), "stale: run scripts/build_docs.py"
    layout = json.loads(text)

    def leaves(node):
        return [node] if isinstance(node, str) else leaves(node["first"]) + leaves(node["second"])

    assert sorted(leaves(layout["layout"])) == sorted(layout["configById"])
    path = next(directory.glob("parallel__it2_varying.mcap"))
    with path.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        topics = {c.topic for c in reader.get_summary().channels.values()}
        parents = {
            tf.parent_frame_id
            for _, _, _, decoded in reader.iter_decoded_messages(topics=["/tf"])
            for tf in decoded.transforms
        }
        first = {}
        for _, channel, message in reader.iter_messages(topics=["/joint_state", "/control", "/controller"]):
            first.setdefault(channel.topic, json.loads(message.data))
    plots = {k: v for k, v in layout["configById"].items() if k.startswith("Plot!")}
    assert len(plots) == 3 * 2
    for j in (0, 1):
        series = [p["value"] for v in plots.values() for p in v["paths"] if p["value"].endswith(f"[{j}]")]
        for want in ("/joint_state.q[", "/joint_state.q_d[", "/joint_state.e[", "/control.tau[", "/control.u_fuzzy["):
            assert f"{want}{j}]" in series
    for panel in plots.values():
        for entry in panel["paths"]:
            assert PATH.match(entry["value"]) and isinstance(resolve(entry["value"], first), float), entry
    (three_d,) = [v for k, v in layout["configById"].items() if k.startswith("3D!")]
    assert set(three_d["topics"]) == {"/scene", "/tf"} <= topics
    assert parents == {"world", "joint1"} and three_d["followTf"] == "world"
    # Neither the frames' labels nor their axes cover the arm (the browser test sees it).
    assert three_d["scene"]["transforms"]["showLabel"] is False
    assert three_d["transforms"] == {f"frame:{f}": {"visible": False} for f in ("world", "joint1", "joint2")}
    model = _models(*recorded[:2])[0]
    np.testing.assert_allclose(three_d["cameraState"]["target"], link_frames(model).rest_position(model, 0))


def test_mcap_metadata_holds_the_config_and_versions(recorded):
    config, results, directory = recorded
    path = Path(f"{recording_stem(directory, results[0].robot, results[0].controller)}.mcap")
    with path.open("rb") as stream:
        metadata = {m.name: m.metadata for m in make_reader(stream).iter_metadata()}
    assert json.loads(metadata["config"]["json"]) == config.model_dump(mode="json", by_alias=True)
    assert metadata["versions"]["mujoco"] == mujoco.__version__ and "git_commit" in metadata["versions"]
    assert metadata["run"]["robot"] == results[0].robot and metadata["run"]["controller"] == results[0].controller
    assert metadata["end"] == {"complete": "true", "ticks": str(len(results[0].trace))}


def _rrd(path: Path) -> tuple[rerun.chunk.RrdReader, dict[str, list]]:
    reader = rerun.chunk.RrdReader(path)
    chunks: dict[str, list] = {}
    for chunk in reader.stream().collect().stream():
        chunks.setdefault(chunk.entity_path, []).append(chunk.to_record_batch())
    return reader, chunks


def _series(batches, component: str) -> tuple[np.ndarray, np.ndarray]:
    """(sim_time ns, values) of one temporal component, in time order."""
    rows = [b for b in batches if "sim_time" in b.schema.names and component in b.schema.names]
    stamps = np.concatenate([b.column("sim_time").cast("int64").to_numpy() for b in rows])
    values = np.concatenate([np.array(b.column(component).to_pylist(), dtype=float) for b in rows])
    order = np.argsort(stamps, kind="stable")
    return stamps[order], values[order]


def test_every_rrd_has_its_entities_and_the_traces_values(recorded):
    config, results, directory = recorded
    models = _models(config, results)
    for result, model in zip(results, models):
        trace = result.trace
        reader, chunks = _rrd(Path(f"{recording_stem(directory, result.robot, result.controller)}.rrd"))
        assert [r.application_id for r in reader.recordings()] == ["mrrsim"] and reader.blueprints()
        parts = _PARTS[result.controller]
        for j in (1, 2):
            fuzzy = [e for e in ("f_lower", "theta") if e in parts]
            for entity in ("position", "rate", "error", "error_rate", "torque", "controller", *fuzzy):
                assert f"/joint{j}/{entity}" in chunks, entity
            assert not {f"/joint{j}/{e}" for e in ("f_lower", "theta") if e not in parts} & set(chunks)
            stamps, position = _series(chunks[f"/joint{j}/position"], "Scalars:scalars")
            np.testing.assert_array_equal(stamps, np.rint(trace.t * 1e9).astype(np.int64))
            np.testing.assert_array_equal(position, np.stack([trace.q, trace.q_d, trace.q_meas], -1)[:, j - 1])
            _, error = _series(chunks[f"/joint{j}/error"], "Scalars:scalars")
            np.testing.assert_array_equal(error[:, 0], trace.e[:, j - 1])
            _, torque = _series(chunks[f"/joint{j}/torque"], "Scalars:scalars")
            series = [
                trace.tau,
                trace.tau_cmd,
                trace.tau_d,
                *(trace.controller[p] for p in ("u_pd", "u_fuzzy") if p in parts),
            ]
            np.testing.assert_array_equal(torque, np.stack(series, -1)[:, j - 1])
            if "theta" in parts:
                _, theta = _series(chunks[f"/joint{j}/theta"], "Scalars:scalars")
                np.testing.assert_array_equal(theta, trace.controller["theta"][:, j - 1])
        # The 3D robot: every MJCF geom under its link, and the links' poses every 2nd tick.
        frames = link_frames(model)
        geoms = {f"/robot/{g.link}/{g.name.replace('/', '_')}" for g in frames.geoms}
        assert geoms <= set(chunks) and len(geoms) == model.ngeom
        want_pos, _ = _kinematics(model, trace.q[::2])
        for link in (0, 1):
            stamps, translation = _series(chunks[f"/robot/joint{link + 1}"], "Transform3D:translation")
            np.testing.assert_array_equal(stamps, np.rint(trace.t[::2] * 1e9).astype(np.int64))
            np.testing.assert_allclose(translation.reshape(-1, 3), want_pos[:, link], atol=1e-6)  # stored as float32


def test_every_parquet_column_is_the_traces_series_and_the_metadata_the_runs(recorded):
    """pyarrow's reader: one row per tick, one row group per 37-tick block, each column the Trace's
    series of its name, joint and entry; the config and the end record as JSON metadata."""
    import pyarrow.parquet as pq

    config, results, directory = recorded
    for result in results:
        path = Path(f"{recording_stem(directory, result.robot, result.controller)}.parquet")
        parquet = pq.ParquetFile(path)
        assert parquet.metadata.num_row_groups == math.ceil(len(result.trace) / 37)
        table = parquet.read()
        trace = result.trace
        np.testing.assert_array_equal(table.column("joint_state.t").to_numpy(), trace.t)
        for j in (1, 2):
            np.testing.assert_array_equal(table.column(f"joint_state.q.joint{j}").to_numpy(), trace.q[:, j - 1])
            np.testing.assert_array_equal(table.column(f"joint_state.e.joint{j}").to_numpy(), trace.e[:, j - 1])
            np.testing.assert_array_equal(table.column(f"control.tau.joint{j}").to_numpy(), trace.tau[:, j - 1])
            np.testing.assert_array_equal(
                table.column(f"controller.e.joint{j}").to_numpy(), trace.controller["e"][:, j - 1]
            )
            if "theta" in trace.controller:
                theta = trace.controller["theta"]
                assert f"controller.theta.joint{j}.{theta.shape[2]}" not in table.column_names
                for k in range(theta.shape[2]):
                    np.testing.assert_array_equal(
                        table.column(f"controller.theta.joint{j}.{k}").to_numpy(), theta[:, j - 1, k]
                    )
        meta = {k.decode(): json.loads(v) for k, v in parquet.schema_arrow.metadata.items()}
        assert meta["run"]["controller"] == result.controller
        assert json.loads(meta["config"]["json"])["name"] == config.name
        footer = {k.decode(): v for k, v in parquet.metadata.metadata.items()}
        assert json.loads(footer["end"]) == {"complete": True, "ticks": len(trace), "failure": None}


def test_read_run_gives_back_the_trace_exactly(recorded):
    config, results, directory = recorded
    for result in results:
        back = read_run(Path(f"{recording_stem(directory, result.robot, result.controller)}.mcap"))
        assert back.complete and (back.robot, back.controller) == (result.robot, result.controller)
        for name in TRACE_FIELDS:
            np.testing.assert_array_equal(getattr(back.trace, name), getattr(result.trace, name), err_msg=name)
        assert back.trace.controller.keys() == result.trace.controller.keys()
        for name, values in result.trace.controller.items():
            np.testing.assert_array_equal(back.trace.controller[name], values, err_msg=name)


def test_link_poses_match_mujoco_on_every_standard_robot():
    """The vectorised kinematics against mj_kinematics, over random angles on three robots."""
    from mrrsim.config import standard_robot
    from mrrsim.robot import build

    rng = np.random.default_rng(3)
    for name in ("parallel", "perpendicular", "three_joint"):
        model = build(standard_robot(name))[0]
        frames = link_frames(model)
        q = rng.uniform(-np.pi, np.pi, (50, len(frames.names)))
        pos, quat = frames.poses(model, q)
        want_pos, want_quat = _kinematics(model, q)
        np.testing.assert_allclose(pos, want_pos, atol=1e-12)
        np.testing.assert_allclose(quat, want_quat, atol=1e-12)
        # Each drawn geom, placed by its link's pose and its pose in the link, is where MuJoCo has it.
        data = mujoco.MjData(model)
        data.qpos[frames.qpos_adr] = q[0]
        mujoco.mj_kinematics(model, data)
        index = {name: i for i, name in enumerate(frames.names)}
        for geom in frames.geoms:
            g = model.geom(geom.name).id
            if geom.link == "base":
                link_pos, link_mat = np.zeros(3), np.eye(3)
            else:
                link_pos, link_mat = pos[0, index[geom.link]], np.empty(9)
                mujoco.mju_quat2Mat(link_mat, quat[0, index[geom.link]])
                link_mat = link_mat.reshape(3, 3)
            geom_mat = np.empty(9)
            mujoco.mju_quat2Mat(geom_mat, geom.quat)
            np.testing.assert_allclose(link_pos + link_mat @ geom.pos, data.geom_xpos[g], atol=1e-12)
            np.testing.assert_allclose(link_mat @ geom_mat.reshape(3, 3), data.geom_xmat[g].reshape(3, 3), atol=1e-12)


def _cli(*args: str, **popen) -> subprocess.Popen:
    """The installed mrrsim script with SIGINT as a terminal gives it (a background job's children
    inherit SIGINT ignored, and a Python started so never raises KeyboardInterrupt)."""
    env = {**os.environ, "PYTHONPATH": str(TESTS)}
    script = Path(sys.executable).with_name("mrrsim")
    return subprocess.Popen(
        [str(script), *args],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
        **popen,
    )


def _check_partial(directory: Path, reason: str) -> dict[str, int]:
    """Every recording finished and readable, holding the same ticks t_k = k·T from 0; results.json
    incomplete with the interruption as each run's failure. Returns ticks per run."""
    document = json.loads((directory / "results.json").read_text())
    assert document["complete"] is False
    assert all(r["failed"] and reason in r["failure"] for r in document["runs"]) and document["runs"]
    ticks = {}
    for path in sorted(directory.glob("*.mcap")):
        run = read_run(path)
        n = len(run.trace)
        assert not run.complete and run.metadata["end"]["ticks"] == str(n) and n > 0
        np.testing.assert_allclose(run.trace.t, np.arange(n) * 0.01, atol=1e-12)
        with path.open("rb") as stream:
            summary = make_reader(stream).get_summary()  # the summary section was written
        assert summary.statistics.message_count == 3 * n + n + 1  # 3 channels, the link frames, the scene
        _, chunks = _rrd(path.with_suffix(".rrd"))
        stamps, position = _series(chunks["/joint1/position"], "Scalars:scalars")
        np.testing.assert_array_equal(position[:, 0], run.trace.q[:, 0])
        entry = next(
            r for r in document["runs"] if recording_stem(directory, r["robot"], r["controller"]).name == path.stem
        )
        assert f"t = {run.trace.t[-1]:.2f} s" in entry["failure"]
        ticks[path.stem] = n
    assert len(ticks) == len(document["runs"])
    return ticks


def test_an_exception_mid_run_leaves_finished_recordings_up_to_it(tmp_path):
    """A user law that raises on its 41st call: every run's files hold exactly ticks 0-39, equal
    to the same runs made without the failure."""
    controllers = (
        "controllers=[{name: PD, type: pd}, {name: flaky, type: custom, path: 'custom_laws:FailsAfter',"
        " params: {calls: 40}}]"
    )
    sets = ["sim.duration=2", "robots=[parallel]", controllers, "record.block_ticks=16"]
    process = _cli("run", str(PAPER), "--quiet", "--logs", str(tmp_path), *sum((["--set", s] for s in sets), []))
    _, err = process.communicate(timeout=300)
    assert process.returncode != 0 and "RuntimeError" in err
    (directory,) = tmp_path.iterdir()
    ticks = _check_partial(directory, "RuntimeError")
    assert set(ticks.values()) == {40}
    sys.path.insert(0, str(TESTS))
    try:
        clean = run_suite(
            load_experiment(PAPER, ["sim.duration=0.4", "robots=[parallel]", controllers.replace("40", "1000")]),
            progress=False,
        )
    finally:
        sys.path.remove(str(TESTS))
    for result in clean:
        back = read_run(Path(f"{recording_stem(directory, result.robot, result.controller)}.mcap"))
        for name in TRACE_FIELDS:
            np.testing.assert_array_equal(getattr(back.trace, name), getattr(result.trace, name), err_msg=name)


def test_sigint_mid_run_leaves_finished_recordings_and_incomplete_results(tmp_path):
    process = _cli(
        "run",
        str(PAPER),
        "--quiet",
        "--logs",
        str(tmp_path),
        "--set",
        "sim.duration=600",
        "--set",
        "record.block_ticks=50",
    )
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not list(tmp_path.glob("*/*.mcap")):
        time.sleep(0.05)
    assert list(tmp_path.glob("*/*.mcap")), "the run never started recording"
    time.sleep(0.5)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130, err
    (directory,) = tmp_path.iterdir()
    ticks = _check_partial(directory, "interrupted (SIGINT)")
    assert len(set(ticks.values())) == 1 and next(iter(ticks.values())) < 60000


@pytest.mark.slow
def test_no_record_writes_no_recordings_and_plot_redraws_the_figures_from_recordings_alone(tmp_path, mrrsim_cli):
    """The console script for the recorded run and its redrawing; the same entry point in-process
    for the unrecorded run and the refusals."""
    from mrrsim.cli import main

    common = ("run", str(PAPER), "--quiet", "--set", "sim.duration=1", "--set", "robots=[parallel]")
    assert main([*common, "--logs", str(tmp_path / "bare"), "--no-record"]) == 0
    (bare_dir,) = (tmp_path / "bare").iterdir()
    assert not list(bare_dir.glob("*.mcap")) and not list(bare_dir.glob("*.rrd"))
    assert main(["plot", str(bare_dir)]) == 2

    full = mrrsim_cli(*common, "--logs", str(tmp_path / "full"))
    assert full.returncode == 0, full.stderr
    (run_dir,) = (tmp_path / "full").iterdir()
    figures = sorted(p.name for p in run_dir.glob("*.png"))
    assert len(figures) == 8 and len(list(run_dir.glob("*.mcap"))) == len(list(run_dir.glob("*.rrd"))) == 5
    for name in ("results.json", "config.yaml", "table.md"):  # the recordings alone
        (run_dir / name).unlink()
    out = mrrsim_cli("plot", str(run_dir), "--out", str(tmp_path / "again"))
    assert out.returncode == 0, out.stderr
    assert sorted(p.name for p in (tmp_path / "again").glob("*.png")) == figures
    for name in figures:  # the same data drawn the same way gives the same bytes
        assert (tmp_path / "again" / name).read_bytes() == (run_dir / name).read_bytes(), name

    view = mrrsim_cli("view", str(run_dir), "--dry-run")
    assert view.returncode == 0 and "-m rerun" in view.stdout and view.stdout.count(".rrd") == 5
    assert main(["view", str(tmp_path / "nowhere")]) == 2


@pytest.mark.parametrize("stop", ["SIGINT", "SIGTERM"])
def test_view_web_serves_the_viewer_on_loopback_and_a_headless_view_says_to_use_it(recorded, stop):
    """On this machine without a display: plain ``mrrsim view`` refuses with a pointer to --web;
    ``mrrsim view --web`` prints a loopback URL whose page is Rerun's web viewer, pointing at a
    gRPC proxy that holds the run's recordings, and stops, with the viewer, on Ctrl-C or SIGTERM."""
    import os
    import signal
    import subprocess
    import sys
    import time
    import urllib.parse
    import urllib.request

    _, _, directory = recorded
    script = str(Path(sys.executable).with_name("mrrsim"))
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    plain = subprocess.run([script, "view", str(directory)], capture_output=True, text=True, env=env)
    assert plain.returncode == 2 and "mrrsim view --web" in plain.stderr
    process = subprocess.Popen(
        [script, "view", str(directory), "--web"],
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
        env=env,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        line = process.stdout.readline()
        assert "recording(s): http://127.0.0.1:" in line and line.count(".rrd") == 0
        url = line.split(": ", 1)[1].strip()
        assert urllib.parse.unquote(urllib.parse.urlparse(url).query).startswith("url=rerun+http://127.0.0.1:")
        deadline, page = time.monotonic() + 60, None
        while time.monotonic() < deadline and page is None:
            try:
                page = urllib.request.urlopen(url, timeout=5).read().decode()
            except OSError:
                time.sleep(0.2)
        assert page is not None and "rerun" in page.lower()
    finally:
        process.send_signal(getattr(signal, stop))
        process.wait(timeout=30)
    assert process.returncode == 0
    deadline = time.monotonic() + 10  # the viewer's own process stopped with it: nothing serves the page
    while time.monotonic() < deadline:
        try:
            urllib.request.urlopen(url, timeout=1)
            time.sleep(0.2)
        except OSError:
            break
    else:
        raise AssertionError(f"{url} is still served after mrrsim view stopped")


def test_the_default_blueprint_frames_the_whole_swing_and_views_theta_and_the_firing_strengths(recorded):
    """The Rerun blueprint of an IT2 varying run, per robot: per joint, views of q, e, τ, Θ and both
    firing strengths, each on an entity the .rrd holds; and the 3D camera sees every geom of the arm
    at every recorded tick (by mj_kinematics) within 25° of its line of sight."""
    import rerun.blueprint as rrb

    from mrrsim.record.rerun_file import blueprint

    config, results, directory = recorded
    for result, model in zip(results, _models(config, results)):
        if result.controller != "IT2 varying":
            continue
        frames = link_frames(model)
        plan = blueprint(2, frames.rest_position(model, 0), float(model.stat.extent))
        views, stack = [], [plan.root_container]
        while stack:
            node = stack.pop()
            if isinstance(node, rrb.View):
                views.append(node)
            else:
                stack += list(node.contents)
        origins = {v.origin for v in views}
        entities = ("position", "error", "torque", "theta", "f_lower", "f_upper")
        assert {f"/joint{j}/{e}" for j in (1, 2) for e in entities} <= origins
        _, chunks = _rrd(Path(f"{recording_stem(directory, result.robot, result.controller)}.rrd"))
        assert origins <= set(chunks), origins - set(chunks)
        (robot,) = [v for v in views if v.origin == "/robot"]
        eye = robot.properties["EyeControls3D"]
        position = np.array(eye.position.as_arrow_array().to_pylist()[0])
        target = np.array(eye.look_target.as_arrow_array().to_pylist()[0])
        data = mujoco.MjData(model)
        robot_joints = RobotReadout.from_model(model).joints
        sight = (target - position) / np.linalg.norm(target - position)
        for q in result.trace.q:
            data.qpos[[j.qpos_adr for j in robot_joints]] = q
            mujoco.mj_kinematics(model, data)
            rays = data.geom_xpos - position
            angles = np.degrees(np.arccos(rays @ sight / np.linalg.norm(rays, axis=1)))
            assert angles.max() < 25.0, (result.robot, angles.max())  # a 50° cone: within Rerun's field of view


@pytest.mark.slow
def test_extra_figure_formats_write_every_figure_also_as_svg_and_pdf(tmp_path, mrrsim_cli):
    """``record.extra_figure_formats``: beside each PNG, an SVG that an XML parser reads as SVG of
    the PNG's proportions with the curves in it as paths, and a PDF with its header and trailer."""
    import struct
    import xml.etree.ElementTree as ElementTree

    out = mrrsim_cli(
        "run", str(PAPER), "--quiet", "--no-record", "--logs", str(tmp_path),
        "--set", "sim.duration=1", "--set", "robots=[parallel]", "--set", "record.extra_figure_formats=[svg, pdf]",
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    (run_dir,) = tmp_path.iterdir()
    pngs = sorted(run_dir.glob("*.png"))
    assert len(pngs) == 8
    for png in pngs:
        svg = ElementTree.parse(png.with_suffix(".svg")).getroot()
        width, height = struct.unpack(">II", png.read_bytes()[16:24])  # the PNG's IHDR
        aspect = float(svg.get("width").removesuffix("pt")) / float(svg.get("height").removesuffix("pt"))
        assert svg.tag == "{http://www.w3.org/2000/svg}svg" and aspect == pytest.approx(width / height, rel=0.01)
        assert len(svg.findall(".//{http://www.w3.org/2000/svg}path")) > 20
        pdf = png.with_suffix(".pdf").read_bytes()
        assert pdf.startswith(b"%PDF-") and pdf.rstrip().endswith(b"%%EOF")


def test_the_comparison_recording_overlays_every_controllers_error_in_deg_and_torque_per_joint(recorded, tmp_path):
    """compare.rrd from the run's MCAP files, read by Rerun's RrdReader: per robot and joint, each
    controller's e (in deg) and τ on its own entity under one plot's origin, equal to the Trace's,
    on sim_time; the blueprint has a tab per robot and for each joint an error and a torque plot."""
    import rerun.blueprint as rrb

    from mrrsim.record import slug
    from mrrsim.record.compare import blueprint, write_comparison

    config, results, directory = recorded
    out = write_comparison(sorted(directory.glob("*.mcap")), tmp_path / "compare.rrd")
    _, chunks = _rrd(out)
    for result in results:
        for j in (1, 2):
            stem = f"/{slug(result.robot)}/joint{j}"
            stamps, error = _series(chunks[f"{stem}/error/{slug(result.controller)}"], "Scalars:scalars")
            np.testing.assert_array_equal(stamps, np.rint(result.trace.t * 1e9).astype(np.int64))
            np.testing.assert_allclose(error[:, 0], result.trace.e[:, j - 1] * 180 / np.pi, rtol=1e-12)
            _, torque = _series(chunks[f"{stem}/torque/{slug(result.controller)}"], "Scalars:scalars")
            np.testing.assert_array_equal(torque[:, 0], result.trace.tau[:, j - 1])
    plan = blueprint(["parallel", "perpendicular"], {"parallel": 2, "perpendicular": 2})
    tabs = plan.root_container
    assert isinstance(tabs, rrb.Tabs) and [t.name for t in tabs.contents] == ["parallel", "perpendicular"]
    for tab, robot in zip(tabs.contents, ("parallel", "perpendicular")):
        columns = list(tab.contents)
        assert [[v.origin for v in c.contents] for c in columns] == [
            [f"/{robot}/joint{j}/error", f"/{robot}/joint{j}/torque"] for j in (1, 2)
        ]


def test_view_compare_writes_the_comparison_and_opens_it_alone(recorded, tmp_path):
    import shutil

    _, _, directory = recorded
    run = tmp_path / "run"
    shutil.copytree(directory, run)
    mrrsim = Path(sys.executable).with_name("mrrsim")
    done = subprocess.run([mrrsim, "view", str(run), "--compare", "--web", "--dry-run"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert f"wrote {run / 'compare.rrd'} from 10 recordings" in done.stdout
    command = done.stdout.splitlines()[1]
    assert command.endswith(str(run / "compare.rrd")) and "__pd.rrd" not in command
    plain = subprocess.run([mrrsim, "view", str(run), "--web", "--dry-run"], capture_output=True, text=True)
    assert plain.stdout.count(".rrd") == 10 and "compare.rrd" not in plain.stdout
