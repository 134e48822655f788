"""Videos and snapshot strips of the experiments, rendered offscreen by REPLAY of the per-trial logs.

A trial logs the robot's joint positions q = [x, y, theta, q1..q7] (and, at the door, the door and
lever angles) every control cycle. Replaying sets those joints into a renderer's own copy of the scene
and draws it, so the trial loops neither render nor wait for rendering, and a video can be made again
from the saved logs (``<out>/logs/<experiment>/*.npz``) at any size or rate.

    python -m vamm.experiments door --demo --video --out results
    # results/video/door_scenario1_trial0.gif and door_scenario1_trial0_snapshots.png

The door's snapshots are taken at the phase boundaries, as the paper's Fig. 12 shows the WMM: the
initial pose, then the starts of B (approach), C (grasp), D (press), E (push), and the final pose.
"""

import pathlib

import numpy as np

from . import common

# Joint names of the scene files (wmm.xml, door.xml), in the order of the logged q.
COORDINATE_JOINTS = ["base_x", "base_y", "base_yaw"] + [f"joint_{i}" for i in range(1, 8)]
PHASE_NAMES = {1: "A avoid", 2: "B approach", 3: "C grasp", 4: "D press", 5: "E push"}

# Which trial's log each experiment shows, and the free camera that frames it (lookat m, distance m,
# azimuth and elevation deg).
SHOWN = {
    "door": ("door", "scenario1_trial0"),
    "tracking": ("tracking", "scenario1_trial0"),
    "hand-guiding": ("hand_guiding", "translational_variable_trial0"),
    "valve": ("valve", "variable_trial0"),
}
CAMERAS = {
    "door": dict(lookat=(1.4, 0.1, 0.6), distance=3.9, azimuth=32.0, elevation=-26.0),
    "tracking": dict(lookat=(0.3, 0.1, 0.5), distance=3.0, azimuth=35.0, elevation=-30.0),
    "hand-guiding": dict(lookat=(0.4, 0.0, 0.6), distance=2.2, azimuth=45.0, elevation=-20.0),
    "valve": dict(lookat=(0.7, 0.0, 1.0), distance=1.3, azimuth=40.0, elevation=-15.0),
}


def log_path(out, experiment):
    directory, stem = SHOWN[experiment]
    return pathlib.Path(out) / "logs" / directory / f"{stem}.npz"


def load_log(path):
    with np.load(path) as data:
        return {key: data[key] for key in data.files}


def scene_of(experiment, log, config):
    """The scene the trial ran in: the door scene with the trial's box, the valve, or the WMM alone."""
    import vamm.sim

    if experiment == "valve":
        return vamm.sim.load("valve")
    if experiment != "door":
        return vamm.sim.load("hand_guiding")
    scene = vamm.sim.SceneSpec.door_opening()
    if "obstacle_true" in log:
        size = float(log["obstacle_size"][0])
        x, y = (float(v) for v in log["obstacle_true"])
        scene.obstacles = [vamm.sim.BoxObstacle(x=x, y=y, yaw=0.0, length=size, width=size,
                                                height=config["door"]["obstacle_height_m"])]
    return vamm.sim.load(scene)


class Replay:
    """Renders the states of a trial log: q (and door, lever or valve when logged) set into the renderer's
    copy of the scene."""

    def __init__(self, experiment, log, config=None, width=400, height=300, camera=None):
        import vamm.render

        if "q" not in log:
            raise ValueError(f"{experiment}: the log has no joint positions 'q' to replay")
        self.log = log
        self.sim = scene_of(experiment, log, config or common.load_config())
        self.renderer = vamm.render.Renderer(self.sim, width=width, height=height)
        self.camera = camera or vamm.render.Camera(**CAMERAS[experiment])

    @property
    def times(self):
        return self.log["t"][:, 0]

    def frame(self, index):
        """The RGB image (height, width, 3) of log row `index`."""
        q = self.log["q"][index]
        for name, value in zip(COORDINATE_JOINTS, q):
            self.renderer.set_joint(name, float(value))
        if "door" in self.log and self.sim.has_door:
            self.renderer.set_joint("door_hinge", float(self.log["door"][index, 0]))
            self.renderer.set_joint("lever_hinge", float(self.log["lever"][index, 0]))
        if "valve" in self.log and self.sim.has_valve:
            self.renderer.set_joint("valve_stem", float(self.log["valve"][index, 0]))
        return self.renderer.render(self.camera)

    def frames(self, indices):
        return [self.frame(i) for i in indices]

    def labelled_frames(self, indices):
        """Frames with the trial time (and the door phase) written in a corner: a viewer knows where in
        the trial a frame is, and no two frames of a video are identical (a GIF writer would merge them)."""
        from PIL import Image, ImageDraw

        result = []
        for i in indices:
            image = Image.fromarray(self.frame(i))
            text = f"t = {self.times[i]:5.2f} s"
            if "phase" in self.log:
                text += "   " + PHASE_NAMES.get(int(self.log["phase"][i, 0]), "done")
            draw = ImageDraw.Draw(image)
            draw.rectangle((4, 4, 8 + 6 * len(text), 18), fill=(255, 255, 255))
            draw.text((6, 5), text, fill=(0, 0, 0))
            result.append(np.asarray(image))
        return result


def frame_indices(t, fps, speed=1.0):
    """Log rows of a video at `fps` frames per second of playback, `speed` seconds of trial a second:
    the first row at or after each frame's time, the last row included."""
    t = np.asarray(t, dtype=float)
    if t.size == 0:
        return np.zeros(0, dtype=int)
    step = speed / fps
    count = int(np.floor((t[-1] - t[0]) / step + 1e-9)) + 1
    wanted = t[0] + step * np.arange(count)
    indices = np.minimum(np.searchsorted(t, wanted - 1e-9), t.size - 1)
    if indices[-1] != t.size - 1:
        indices = np.append(indices, t.size - 1)
    return indices


def phase_boundaries(log):
    """Rows of the door log at which Fig. 12's snapshots are taken: the first row, the first row of each
    phase B-E that was reached, and the last row; with their labels."""
    phase = log["phase"][:, 0].astype(int)
    t = log["t"][:, 0]
    rows, labels = [0], [f"initial pose, A ({t[0]:.1f} s)"]
    for number in range(2, 6):
        inside = np.flatnonzero(phase == number)
        if inside.size:
            rows.append(int(inside[0]))
            labels.append(f"{PHASE_NAMES[number - 1][0]}/{PHASE_NAMES[number]} ({t[inside[0]]:.1f} s)")
    rows.append(len(t) - 1)
    labels.append(f"final pose ({t[-1]:.1f} s)")
    return rows, labels


def even_instants(log, count=5):
    t = log["t"][:, 0]
    rows = np.unique(np.linspace(0, len(t) - 1, count).round().astype(int))
    return [int(r) for r in rows], [f"t = {t[r]:.1f} s" for r in rows]


def write_gif(frames, path, fps):
    """An animated GIF, one palette a frame, looping; returns the path."""
    from PIL import Image

    if not frames:
        raise ValueError("write_gif: no frames")
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    images = [Image.fromarray(np.asarray(f, dtype=np.uint8)).quantize(colors=128, method=Image.Quantize.MEDIANCUT)
              for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(round(1000.0 / fps)), loop=0,
                   optimize=True, disposal=1)
    return path


def write_strip(frames, labels, path, title=None):
    """The snapshots side by side with their labels (a PNG); returns the path."""
    plt = common.figure_module()
    count = len(frames)
    height, width = frames[0].shape[:2]
    fig, axes = plt.subplots(1, count, figsize=(2.4 * count, 2.4 * height / width + 0.5))
    for ax, image, label, letter in zip(np.atleast_1d(axes), frames, labels, "abcdefghij"):
        ax.imshow(image)
        ax.set_title(f"({letter}) {label}", fontsize=8)
        ax.axis("off")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def make_video(experiment, out, fps=8.0, speed=2.0, width=400, height=300, config=None):
    """The GIF of the shown trial of `experiment` (from its log under `out`) and its snapshot strip, in
    <out>/video/. Returns (gif path, strip path, number of frames)."""
    log = load_log(log_path(out, experiment))
    replay = Replay(experiment, log, config, width, height)
    indices = frame_indices(replay.times, fps, speed)
    stem = f"{experiment.replace('-', '_')}_{SHOWN[experiment][1]}"
    video = pathlib.Path(out) / "video"
    gif = write_gif(replay.labelled_frames(indices), video / f"{stem}.gif", fps)
    rows, labels = phase_boundaries(log) if experiment == "door" else even_instants(log)
    title = {"door": "Door opening, scenario 1: snapshots at the phase boundaries (cf. Fig. 12)",
             "tracking": "Dual-trajectory tracking, scenario 1",
             "hand-guiding": "Hand guiding, variable admittance, translational push",
             "valve": "Valve turning, variable admittance"}[experiment]
    strip = write_strip(replay.frames(rows), labels, video / f"{stem}_snapshots.png", title)
    return gif, strip, len(indices)
