"""The robot in 3-D in a web browser, live or from an LCM log, and a log exported to MCAP.

  pronk-view [--lcm URL]                   live: the controller's estimate (PRONK_STATE), the
                                           emulator's truth as a grey ghost (PRONK_GROUND_TRUTH,
                                           when it is published), the plan in force (PRONK_PLAN:
                                           footholds, support polygon, ZMP, CoM path)
  pronk-view --log run.lcm                 the same from a log, with a time slider, play/pause and
                                           speed in the page
  pronk-view --log run.lcm --mcap run.mcap the log as MCAP for Foxglove (frames of every link, the
                                           robot as primitives, footholds and ZMP), then exit

The page is served by viser (http://HOST:PORT); the robot is drawn from its URDF (yourdfpy), its
collision geometry, since Pronk's URDFs carry no visuals of their own.
"""
import argparse
import json
import math
import os
import struct
import sys
import threading
import time

import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ESTIMATE_COLOUR = (0.95, 0.45, 0.05)
FORCE_SCALE = 0.002  # m of arrow per N
TRUTH_COLOUR = (0.55, 0.55, 0.55, 0.35)
CAMERA_FOV = 0.9  # rad, vertical, for a fixed camera (--camera)


class Robot:
    """The robot config's joint order and URDF."""

    def __init__(self, config):
        with open(config) as f:
            cfg = yaml.safe_load(f)
        self.urdf_path = os.path.join(os.path.dirname(config), cfg["urdf"])
        self.joints = [j for leg in cfg["legs"] for j in leg["joints"]]
        self.feet = [leg["foot"] for leg in cfg["legs"]]
        self.name = cfg.get("name", os.path.basename(config))


class Frame:
    """One instant of the run: the estimate, the truth (or None) and the plan in force (or None)."""

    def __init__(self):
        self.t = 0.0
        self.estimate = None  # (p, xyzw, q)
        self.truth = None
        self.plan = None
        self.mode = ""
        self.gait = ""
        self.contact = None  # (in contact per leg, estimated normal force per leg, N)
        self.truth_feet = None  # (foot positions, contact forces), world


def decode(cls, data):
    try:
        return cls.decode(data)
    except (ValueError, struct.error):
        return None


class Track:
    """What the view shows, updated message by message (live) or replayed (log)."""

    def __init__(self):
        self.frame = Frame()
        self.lock = threading.Lock()

    def take(self, channel, data):
        from pronk_lcm import controller_state_t, ground_truth_t, plan_t
        with self.lock:
            f = self.frame
            if channel == "PRONK_STATE":
                s = decode(controller_state_t, data)
                if s is not None:
                    f.t, f.mode, f.gait = s.utime * 1e-6, s.mode, s.gait
                    f.estimate = (list(s.position), list(s.quaternion), list(s.q))
                    f.contact = (list(s.contact), list(s.normal_force))
            elif channel == "PRONK_GROUND_TRUTH":
                g = decode(ground_truth_t, data)
                if g is not None:
                    f.truth = (list(g.position), list(g.quaternion), list(g.q))
                    f.truth_feet = ([list(p) for p in g.foot_position], [list(x) for x in g.foot_force])
            elif channel == "PRONK_PLAN":
                p = decode(plan_t, data)
                if p is not None:
                    p.leg_swings = list(p.leg_swings)
                    p.foothold = [list(x) for x in p.foothold]
                    f.plan = p

    def snapshot(self):
        with self.lock:
            f = Frame()
            f.__dict__.update(self.frame.__dict__)
            return f


def read_log(path):
    """Every message of the view's channels, in order: [(t, channel, data)], t from PRONK_STATE's
    clock (the log's own timestamps are the recorder's wall clock)."""
    import lcm
    from pronk_lcm import controller_state_t
    events, t = [], 0.0
    for ev in lcm.EventLog(path, "r"):
        if ev.channel not in ("PRONK_STATE", "PRONK_GROUND_TRUTH", "PRONK_PLAN"):
            continue
        if ev.channel == "PRONK_STATE":
            s = decode(controller_state_t, ev.data)
            if s is None:
                continue
            t = s.utime * 1e-6
        events.append((t, ev.channel, ev.data))
    if not any(c == "PRONK_STATE" for _, c, _ in events):
        raise SystemExit(f"pronk-view: {path}: no PRONK_STATE messages")
    return events


class View:
    """The viser scene: the robot at the estimate, the truth's ghost, the plan, a ground grid."""

    def __init__(self, server, robot, follow, camera):
        import yourdfpy
        from viser.extras import ViserUrdf
        self.server, self.robot, self.follow, self.camera = server, robot, follow, camera
        urdf = yourdfpy.URDF.load(robot.urdf_path, load_collision_meshes=True, build_collision_scene_graph=True)
        server.scene.add_grid("/ground", width=20, height=20, cell_size=0.5, position=(0, 0, 0))
        self.base = server.scene.add_frame("/estimate", show_axes=False, visible=False)  # until a state comes
        self.model = urdf  # its configuration is the one shown (ViserUrdf.update_cfg sets it)
        self.urdf = ViserUrdf(server, urdf, root_node_name="/estimate", load_meshes=False, load_collision_meshes=True,
                              collision_mesh_color_override=ESTIMATE_COLOUR)
        self.ghost_base = server.scene.add_frame("/truth", show_axes=False, visible=False)
        self.ghost = ViserUrdf(server, yourdfpy.URDF.load(robot.urdf_path, load_collision_meshes=True,
                                                          build_collision_scene_graph=True),
                               root_node_name="/truth", load_meshes=False, load_collision_meshes=True,
                               collision_mesh_color_override=TRUTH_COLOUR)
        order = list(self.urdf.get_actuated_joint_names())
        self.index = [robot.joints.index(n) for n in order]  # config order → viser's order
        self.plan_nodes, self.force_nodes = [], []
        self.status = server.gui.add_markdown("waiting for the controller's state ...")
        server.on_client_connect(self.place_camera)

    def place_camera(self, client):
        if self.camera is not None:
            position, look_at = self.camera
            client.camera.position = position
            client.camera.look_at = look_at
            client.camera.up_direction = (0.0, 0.0, 1.0)
            client.camera.fov = CAMERA_FOV

    def pose(self, base, urdf, state):
        p, xyzw, q = state
        base.position = tuple(p)
        base.wxyz = (xyzw[3], xyzw[0], xyzw[1], xyzw[2])
        urdf.update_cfg(np.array([q[i] for i in self.index]))

    def show(self, f):
        if f.estimate is None:
            return
        self.base.visible = True
        self.pose(self.base, self.urdf, f.estimate)
        if f.truth is not None:
            self.ghost_base.visible = True
            self.pose(self.ghost_base, self.ghost, f.truth)
        self.show_forces(f)
        if f.plan is not None:
            self.show_plan(f.plan, f.t)
        gait = f", gait **{f.gait}**" if f.mode == "LOCOMOTION" and f.gait else ""
        self.status.content = f"**{self.robot.name}** t {f.t:.2f} s, mode **{f.mode}**{gait}"
        if self.follow:
            p = f.estimate[0]
            for client in self.server.get_clients().values():
                client.camera.look_at = (p[0], p[1], 0.3)
                client.camera.position = (p[0] + 0.3, p[1] - 2.2, 1.1)

    def show_forces(self, f):
        """Contact forces as arrows: the estimate's normal forces at the feet where the estimate
        has them down (orange), and the emulator's true forces (grey) when it publishes them."""
        for n in self.force_nodes:
            n.remove()
        self.force_nodes = []
        arrows, colours = [], []
        if f.contact is not None:
            down, normal = f.contact
            p, xyzw, _ = f.estimate
            rot = quaternion_matrix(xyzw)
            for leg, foot in enumerate(self.robot.feet):
                if down[leg] and normal[leg] > 1.0:
                    m = self.model.get_transform(foot)  # base → foot at the joints shown
                    at = np.array(p) + rot @ m[:3, 3]
                    arrows.append([at, at + [0, 0, normal[leg] * FORCE_SCALE]])
                    colours.append(ESTIMATE_COLOUR)
        if f.truth_feet is not None:
            for at, force in zip(*f.truth_feet):
                if np.linalg.norm(force) > 1.0:
                    arrows.append([at, np.array(at) + np.array(force) * FORCE_SCALE])
                    colours.append((0.4, 0.4, 0.4))
        if arrows:
            self.force_nodes.append(self.server.scene.add_arrows(
                "/forces", np.array(arrows, dtype=np.float32), (np.array(colours) * 255).astype(np.uint8),
                shaft_radius=0.006, head_radius=0.015, head_length=0.03))

    def show_plan(self, pl, t):
        for n in self.plan_nodes:
            n.remove()
        s = self.server.scene
        nodes = []
        feet = np.array([pl.foothold[k] for k in range(4) if pl.leg_swings[k]], dtype=np.float32)
        if len(feet):
            nodes.append(s.add_point_cloud("/plan/footholds", points=feet, colors=(0, 90, 220), point_size=0.04))
        com = np.array(pl.com, dtype=np.float32)
        if len(com) > 1:
            nodes.append(s.add_spline_catmull_rom("/plan/com", com, color=(40, 160, 40), thickness=0.008))
        for k in range(4):
            if pl.leg_swings[k]:
                path = np.array(pl.swing_path[k], dtype=np.float32)
                nodes.append(s.add_spline_catmull_rom(f"/plan/swing{k}", path, color=(0, 90, 220), thickness=0.006))
        # The support polygon and ZMP now (plan time t - t0).
        tau = t - pl.utime * 1e-6
        phase = next((j for j in range(pl.num_phases) if pl.phase_start[j] <= tau < pl.phase_end[j]), None)
        if phase is not None:
            v = [pl.vertex[i] for i in range(pl.num_vertices) if pl.vertex_phase[i] == phase]
            if len(v) >= 2:
                ring = np.array([(x, y, 0.005) for x, y in v + v[:1]], dtype=np.float32)
                nodes.append(s.add_line_segments("/plan/support", np.stack([ring[:-1], ring[1:]], axis=1),
                                                 colors=(200, 30, 30), thickness=0.01))
        if pl.num_samples:
            i = int(np.clip(np.searchsorted(pl.t, tau), 0, pl.num_samples - 1))
            z = pl.zmp[i]
            if np.all(np.isfinite(z)):  # undefined in flight
                nodes.append(s.add_icosphere("/plan/zmp", radius=0.025, color=(255, 200, 0),
                                             position=(z[0], z[1], 0.01)))
        self.plan_nodes = nodes


def serve_live(view, url):
    import lcm
    track = Track()
    lc = lcm.LCM(url)
    for ch in ("PRONK_STATE", "PRONK_GROUND_TRUTH", "PRONK_PLAN"):
        lc.subscribe(ch, track.take)
    print(f"pronk-view: live from {url}", flush=True)
    last = 0.0
    while True:
        lc.handle_timeout(20)
        if time.monotonic() - last > 0.04:  # 25 Hz is plenty for a person
            view.show(track.snapshot())
            last = time.monotonic()


def serve_log(view, server, events):
    """A slider over the log's time, play/pause and a speed; the scene follows the slider."""
    t0 = next(t for t, ch, _ in events if ch == "PRONK_STATE")  # before it there is no robot to draw
    t1 = events[-1][0]
    times = np.array([t for t, _, _ in events])
    folder = server.gui.add_folder("log")
    with folder:
        slider = server.gui.add_slider("time (s)", min=t0, max=t1, step=0.01, initial_value=t0)
        play = server.gui.add_button("Play")
        speed = server.gui.add_slider("speed", min=0.1, max=4.0, step=0.1, initial_value=1.0)
    playing = {"on": False}

    @play.on_click
    def _(_):
        playing["on"] = not playing["on"]
        play.label = "Pause" if playing["on"] else "Play"

    cache = {"t": None}

    def render(t):
        # The newest of each channel at or before t.
        track = Track()
        k = int(np.searchsorted(times, t, side="right"))
        seen = set()
        for i in range(k - 1, -1, -1):
            ch = events[i][1]
            if ch not in seen:
                track.take(ch, events[i][2])
                seen.add(ch)
                if len(seen) == 3:
                    break
        track.frame.t = t
        view.show(track.snapshot())

    print(f"pronk-view: {len(events)} messages, {t0:.2f} to {t1:.2f} s", flush=True)
    last = time.monotonic()
    while True:
        time.sleep(0.03)
        now = time.monotonic()
        if playing["on"]:
            t = slider.value + (now - last) * speed.value
            if t >= t1:
                t = t1
                playing["on"] = False
                play.label = "Play"
            slider.value = t
        last = now
        if cache["t"] != slider.value:
            cache["t"] = slider.value
            render(slider.value)


def export_mcap(robot, events, path):
    """The log as MCAP: /tf (world → base, base → every link, from the joints by yourdfpy's
    kinematics), /robot (the links' collision shapes as primitives, once), /plan (footholds, ZMP)
    and /state (mode and joints, as JSON)."""
    import foxglove
    import yourdfpy
    from foxglove.messages import (Color, CubePrimitive, CylinderPrimitive, FrameTransform, FrameTransforms, Pose,
                                  Quaternion, SceneEntity, SceneUpdate, SpherePrimitive, Timestamp, Vector3)
    urdf = yourdfpy.URDF.load(robot.urdf_path, load_collision_meshes=True, build_collision_scene_graph=True)
    base = urdf.base_link
    links = [ln for ln in urdf.link_map]
    colour = Color(r=ESTIMATE_COLOUR[0], g=ESTIMATE_COLOUR[1], b=ESTIMATE_COLOUR[2], a=1.0)
    order = [n for n in urdf.actuated_joint_names]
    index = [robot.joints.index(n) for n in order]

    def stamp(t):
        return Timestamp(sec=int(t), nsec=int((t - int(t)) * 1e9))

    def pose_of(m):
        q = rotation_to_quaternion(m[:3, :3])
        return Pose(position=Vector3(x=m[0, 3], y=m[1, 3], z=m[2, 3]), orientation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]))

    entities = []
    for name, link in urdf.link_map.items():
        cubes, cylinders, spheres = [], [], []
        for c in link.collisions:
            g, origin = c.geometry, (c.origin if c.origin is not None else np.eye(4))
            if g.box is not None:
                sx, sy, sz = g.box.size
                cubes.append(CubePrimitive(pose=pose_of(origin), size=Vector3(x=sx, y=sy, z=sz), color=colour))
            elif g.cylinder is not None:
                d = 2 * g.cylinder.radius
                cylinders.append(CylinderPrimitive(pose=pose_of(origin), size=Vector3(x=d, y=d, z=g.cylinder.length),
                                                   bottom_scale=1.0, top_scale=1.0, color=colour))
            elif g.sphere is not None:
                d = 2 * g.sphere.radius
                spheres.append(SpherePrimitive(pose=pose_of(origin), size=Vector3(x=d, y=d, z=d), color=colour))
        if cubes or cylinders or spheres:
            entities.append(dict(frame_id=name, id=name, cubes=cubes, cylinders=cylinders, spheres=spheres))
    from pronk_lcm import controller_state_t, plan_t
    writer = foxglove.open_mcap(path, allow_overwrite=True)
    state_schema = {"type": "object", "properties": {"t": {"type": "number"}, "mode": {"type": "string"},
                                                     "q": {"type": "array", "items": {"type": "number"}},
                                                     "position": {"type": "array", "items": {"type": "number"}}}}
    state_channel = foxglove.Channel("/state", message_encoding="json",
                                     schema=foxglove.Schema(name="pronk.ControllerState", encoding="jsonschema",
                                                            data=json.dumps(state_schema).encode()))
    counts = {"/tf": 0, "/plan": 0, "/state": 0}
    first = True
    for t, channel, data in events:
        ns = int(t * 1e9)
        if channel == "PRONK_STATE":
            s = decode(controller_state_t, data)
            if first:
                foxglove.log("/robot", SceneUpdate(entities=[SceneEntity(timestamp=stamp(t), **e) for e in entities]),
                             log_time=ns)
                first = False
            urdf.update_cfg(np.array([s.q[i] for i in index]))
            x, y, z, w = s.quaternion
            tfs = [FrameTransform(timestamp=stamp(t), parent_frame_id="world", child_frame_id=base,
                                  translation=Vector3(x=s.position[0], y=s.position[1], z=s.position[2]),
                                  rotation=Quaternion(x=x, y=y, z=z, w=w))]
            for ln in links:
                if ln == base:
                    continue
                m = urdf.get_transform(frame_to=ln, frame_from=base)
                q = rotation_to_quaternion(m[:3, :3])
                tfs.append(FrameTransform(timestamp=stamp(t), parent_frame_id=base, child_frame_id=ln,
                                          translation=Vector3(x=m[0, 3], y=m[1, 3], z=m[2, 3]),
                                          rotation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3])))
            foxglove.log("/tf", FrameTransforms(transforms=tfs), log_time=ns)
            state_channel.log({"t": t, "mode": s.mode, "q": list(s.q), "position": list(s.position)}, log_time=ns)
            counts["/tf"] += 1
            counts["/state"] += 1
        elif channel == "PRONK_PLAN":
            p = decode(plan_t, data)
            if p is None:
                continue
            swings = list(p.leg_swings)
            feet = [SpherePrimitive(pose=Pose(position=Vector3(x=p.foothold[k][0], y=p.foothold[k][1],
                                                               z=p.foothold[k][2]),
                                              orientation=Quaternion(x=0, y=0, z=0, w=1)),
                                    size=Vector3(x=0.04, y=0.04, z=0.04), color=Color(r=0, g=0.35, b=0.9, a=1))
                    for k in range(4) if swings[k]]
            zmp = [SpherePrimitive(pose=Pose(position=Vector3(x=p.zmp[0][0], y=p.zmp[0][1], z=0.01),
                                             orientation=Quaternion(x=0, y=0, z=0, w=1)),
                                   size=Vector3(x=0.05, y=0.05, z=0.05), color=Color(r=1, g=0.65, b=0, a=1))]
            foxglove.log("/plan", SceneUpdate(entities=[SceneEntity(timestamp=stamp(t), frame_id="world", id="plan",
                                                                     spheres=feet + zmp)]), log_time=ns)
            counts["/plan"] += 1
    writer.close()
    print(f"pronk-view: wrote {path}: {counts['/tf']} frames, {counts['/plan']} plans, {len(entities)} links drawn")


def quaternion_matrix(xyzw):
    x, y, z, w = xyzw
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def rotation_to_quaternion(r):
    """x y z w of a rotation matrix."""
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1.0 + r[0, 0] - r[1, 1] - r[2, 2])) / 2, r[2, 1] - r[1, 2])
    y = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] + r[1, 1] - r[2, 2])) / 2, r[0, 2] - r[2, 0])
    z = math.copysign(math.sqrt(max(0.0, 1.0 - r[0, 0] - r[1, 1] + r[2, 2])) / 2, r[1, 0] - r[0, 1])
    return x, y, z, w


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--robot", default=os.path.join(ROOT, "config", "robots", "a30.yaml"), help="robot config")
    ap.add_argument("--lcm", default="udpm://239.255.76.67:7667?ttl=0", help="LCM URL (live)")
    ap.add_argument("--log", help="an LCM log (lcm-logger, pronk-hil's log.lcm) to replay")
    ap.add_argument("--mcap", help="with --log: write it as MCAP to this file and exit")
    ap.add_argument("--host", default="127.0.0.1", help="address to serve on (0.0.0.0: the network)")
    ap.add_argument("--port", type=int, default=8080)
    ap.add_argument("--camera", type=float, nargs=6, metavar=("X", "Y", "Z", "AT_X", "AT_Y", "AT_Z"),
                    help="a fixed camera (position, point looked at); default: follow the robot")
    a = ap.parse_args()
    if not os.path.exists(a.robot):
        raise SystemExit(f"pronk-view: no robot config {a.robot}")
    robot = Robot(a.robot)
    events = read_log(a.log) if a.log else None
    if a.mcap:
        if events is None:
            raise SystemExit("pronk-view: --mcap needs --log")
        export_mcap(robot, events, a.mcap)
        return
    import viser
    server = viser.ViserServer(host=a.host, port=a.port, verbose=False)
    camera = (tuple(a.camera[:3]), tuple(a.camera[3:])) if a.camera else None
    view = View(server, robot, follow=camera is None, camera=camera)
    print(f"pronk-view: http://{a.host}:{a.port}", flush=True)
    try:
        if events is not None:
            serve_log(view, server, events)
        else:
            serve_live(view, a.lcm)
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    sys.exit(main())
