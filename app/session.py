"""One browser tab: its own controls, scene and simulation, driven by one loop.

Callbacks only record the latest value of a control (a dict, so dragging a slider never
queues a backlog); the session's loop, paced with ``sleep``, applies what changed,
recomputes the motion when needed, and updates the existing scene handles inside
``client.atomic()``. Conventions: +z up, quaternions (w, x, y, z), see app.geometry.
"""

from __future__ import annotations

import math
import threading
import time
import traceback
from collections import deque
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import viser
import viser.uplot

from .ensemble import BODIES_RANGE, SPREAD_RANGE, EnsembleData, EnsembleView, compute_ensemble
from .export import trajectory_bytes
from .geometry import disc_mesh, graticule, material_points_local, quat_from_matrix, sphere_mesh
from .paper_panel import PaperPanel, compute_paper_content
from .presets import BODY_SIZE_RANGE, Preset, list_presets, load_preset, preset_to_toml
from .scene_data import Motion, compute_motion
from .setup import FIELD_RANGES, Setup, check_value

__all__ = ["CONTROLS", "SAMPLES", "Session"]

#: samples per computed motion
SAMPLES = 1500
#: trail chunk size in samples (only the live chunk is resent each frame)
CHUNK = 24
#: the body is drawn this fraction of R above the surface
LIFT = 0.004

# control key -> (label, step); ranges come from FIELD_RANGES
CONTROLS: dict[str, tuple[str, float]] = {
    "split": ("Energy split", 0.01),
    "C1": ("C1", 0.01),
    "C2": ("C2", 0.01),
    "C3": ("C3", 0.01),
    "C4": ("C4", 0.01),
    "kappa1": ("κ1", 0.01),
    "kappa2": ("κ2", 0.01),
    "kappa3": ("κ3", 0.01),
    "sigma1": ("σ1", 0.01),
    "sigma2": ("σ2", 0.01),
    "sigma3": ("σ3", 0.01),
    "lam0": ("λ0", 0.01),
    "m": ("m", 0.01),
    "R": ("R", 0.01),
    "I": ("I", 0.01),
}
#: controls that only the incompressible model uses (disabled for the gyroscope)
INCOMPRESSIBLE_ONLY = ("C4", "sigma1", "sigma2", "sigma3", "lam0")

#: seconds the constants must stand still before the Paper tab is recomputed
PAPER_DELAY = 0.6
#: background work shared by all sessions (the Paper tab's table and figures)
_WORKERS = ThreadPoolExecutor(max_workers=2, thread_name_prefix="geodetics-paper")

DISPLAY_RANGES = {
    "eps": BODY_SIZE_RANGE,
    "trail": (0.0, 50.0),
    "speed": (0.0, 5.0),
    "ens_n": BODIES_RANGE,
    "ens_spread": SPREAD_RANGE,
}


@dataclass
class _Trail:
    """A ring of reusable line-segment handles (slots) showing the trail's chunks: chunk j
    lives in slot j % len(slots); a slot is reassigned (points, colours) rather than
    removed and re-added when the window moves on."""

    handles: dict[int, Any] = field(default_factory=dict)  # slot -> handle
    owner: dict[int, int] = field(default_factory=dict)  # slot -> chunk index shown (-1: hidden)
    filled: dict[int, int] = field(default_factory=dict)  # slot -> head sample drawn
    n_slots: int = 0


class Session:
    """The viewer for one connected client."""

    def __init__(self, client: viser.ClientHandle, preset: str = "paper", fps: float = 30.0) -> None:
        self.client = client
        self.fps = fps
        self._pending: dict[str, Any] = {}
        self._pending_since: float | None = None
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._wake = threading.Event()  # set by a control change: draw the next frame now
        self.frames = 0
        self.latencies: deque[float] = deque(maxlen=1000)  # control change -> first new frame [s]
        self.errors: deque[str] = deque(maxlen=50)
        self.status = ""
        self.presets = {name: load_preset(name) for name in list_presets()}
        self.preset: Preset = self.presets[preset] if preset in self.presets else load_preset(preset)
        self.values: dict[str, Any] = {"model": self.preset.setup.model}
        self.values.update({k: getattr(self.preset.setup, k) for k in CONTROLS})
        self.motion: Motion = compute_motion(self.preset.setup, SAMPLES)
        self.t_play = self.motion.t0
        self.playing = True
        self.speed = 1.0
        self.eps = self.preset.body_size
        self.trail_length = 2.0 * self.motion.period
        self.show_ghost = True
        self.show_reference = True
        self._last: dict[tuple[int, str], Any] = {}
        self._echo: dict[str, deque[Any]] = {}
        self._paper_job: tuple[int, Future[Any]] | None = None
        self._paper_gen = 0
        self._paper_due: float | None = None
        self.downloads: deque[tuple[str, bytes]] = deque(maxlen=8)  # (filename, content) sent
        self._trail = _Trail()
        self._ghost_trail = _Trail()
        self._new_motion_at: float | None = None
        self.ens_on = False
        self.ens_n = 300
        self.ens_spread = 0.3
        self.ens_data: EnsembleData | None = None
        self._ens_job: tuple[int, Future[Any]] | None = None
        self._ens_gen = 0
        self.ens_view = EnsembleView(client.scene)
        self._build_gui()
        self._build_scene()
        self._on_new_motion()
        self._set_status_ok()
        self._thread = threading.Thread(target=self._loop, name=f"geodetics-session-{client.client_id}", daemon=True)

    # -- life cycle ----------------------------------------------------------------------
    def start(self) -> None:
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        self._stop.set()
        self._wake.set()
        if self._thread.is_alive() and threading.current_thread() is not self._thread:
            self._thread.join(timeout)

    @property
    def alive(self) -> bool:
        return self._thread.is_alive()

    # -- recording (callbacks run in viser's threads: they only store the value) ----------
    def _record(self, key: str, value: Any) -> None:
        with self._lock:
            self._pending[key] = value
            if self._pending_since is None:
                self._pending_since = time.perf_counter()
        self._wake.set()

    def _recorder(self, key: str):  # type: ignore[no-untyped-def]
        def cb(event: viser.GuiEvent) -> None:
            if event.client is None:  # a value we set ourselves
                return
            value = event.target.value
            if self._is_echo(key, value):  # the browser repeating a value we sent it
                return
            self._record(key, value)

        return cb

    def _put(self, handle: Any, key: str, value: Any) -> None:
        """Set a control's value from the server side, remembering it so that the browser's
        echo of it is not taken for a user's change."""
        with self._lock:
            self._echo.setdefault(key, deque(maxlen=16)).append(value)
        handle.value = value

    def _is_echo(self, key: str, value: Any) -> bool:
        with self._lock:
            sent = self._echo.get(key, ())
            for old in sent:
                if old == value or (
                    isinstance(old, float)
                    and isinstance(value, int | float)
                    and abs(old - value) <= 1e-9 * max(1.0, abs(old))
                ):
                    return True
        return False

    def _clicker(self, key: str):  # type: ignore[no-untyped-def]
        def cb(event: viser.GuiEvent) -> None:
            self._record(key, True)

        return cb

    # -- GUI -----------------------------------------------------------------------------
    def _build_gui(self) -> None:
        gui = self.client.gui
        gui.configure_theme(control_width="large")
        self.gui_status = gui.add_markdown("")
        tabs = gui.add_tab_group()
        with tabs.add_tab("Motion"):
            with gui.add_folder("Presets"):
                titles = [self.presets[n].title for n in self.presets]
                self.gui_preset = gui.add_dropdown("Preset", titles, initial_value=self.preset.title)
                self.gui_preset.on_update(self._recorder("preset"))
                self.gui_explanation = gui.add_markdown(self.preset.explanation)
            with gui.add_folder("Model"):
                self.gui_model = gui.add_dropdown(
                    "Model", ("gyroscope", "incompressible"), initial_value=self.values["model"]
                )
                self.gui_model.on_update(self._recorder("model"))
            self.gui_controls: dict[str, Any] = {}
            with gui.add_folder("Constants"):
                for key, (label, step) in CONTROLS.items():
                    lo, hi = FIELD_RANGES[key]
                    h = gui.add_slider(
                        label, min=lo, max=hi, step=step, initial_value=float(self.values[key]), hint=_HINTS.get(key)
                    )
                    h.on_update(self._recorder(key))
                    self.gui_controls[key] = h
            with gui.add_folder("Playback"):
                self.gui_play = gui.add_button("Pause")
                self.gui_play.on_click(self._clicker("play"))
                self.gui_step = gui.add_button("Step")
                self.gui_step.on_click(self._clicker("step"))
                self.gui_reset = gui.add_button("Reset")
                self.gui_reset.on_click(self._clicker("reset"))
                self.gui_speed = gui.add_slider("Speed", *DISPLAY_RANGES["speed"], step=0.05, initial_value=self.speed)
                self.gui_speed.on_update(self._recorder("speed"))
                self.gui_time = gui.add_slider(
                    "Time", self.motion.t0, self.motion.t1, step=1e-3, initial_value=self.t_play
                )
                self.gui_time.on_update(self._recorder("time"))
            with gui.add_folder("Display"):
                self.gui_eps = gui.add_slider("Body size", *DISPLAY_RANGES["eps"], step=0.005, initial_value=self.eps)
                self.gui_eps.on_update(self._recorder("eps"))
                self.gui_trail = gui.add_slider(
                    "Trail length",
                    *DISPLAY_RANGES["trail"],
                    step=0.1,
                    initial_value=round(self.trail_length, 1),
                    hint="in model time units",
                )
                self.gui_trail.on_update(self._recorder("trail"))
                self.gui_ghost = gui.add_checkbox(
                    "Ghost geodesic",
                    initial_value=self.show_ghost,
                    hint="a body from the same point with the same velocity and no spin (C3 = 0)",
                )
                self.gui_ghost.on_update(self._recorder("ghost"))
                self.gui_ref = gui.add_checkbox(
                    "Reference geodesic",
                    initial_value=self.show_reference,
                    hint="the meridian the paper compares with (eq82b)",
                )
                self.gui_ref.on_update(self._recorder("reference"))
            with gui.add_folder("Ensemble", expand_by_default=False):
                self.gui_ens = gui.add_checkbox(
                    "Ensemble mode", initial_value=False, hint="N bodies from a spread around this case"
                )
                self.gui_ens.on_update(self._recorder("ensemble"))
                self.gui_ens_n = gui.add_slider("Bodies", *BODIES_RANGE, step=1, initial_value=self.ens_n)
                self.gui_ens_n.on_update(self._recorder("ens_n"))
                self.gui_ens_spread = gui.add_slider("Spread", *SPREAD_RANGE, step=0.01, initial_value=self.ens_spread)
                self.gui_ens_spread.on_update(self._recorder("ens_spread"))
                self.gui_ens_summary = gui.add_markdown("Off.")
                self.gui_ens_plot = gui.add_uplot(
                    data=(np.array([0.0, 1.0]), np.array([0.0, 0.0])),
                    series=(
                        viser.uplot.Series(label="t"),
                        viser.uplot.Series(label="spread [deg]", stroke="#2a8", width=2),
                    ),
                    title="Spread of the positions (RMS angle from their mean)",
                    aspect=2.0,
                )
            with gui.add_folder("Readouts"):
                self.gui_readout = gui.add_markdown("")
                self.gui_orbit = gui.add_markdown("")
            with gui.add_folder("Plots", expand_by_default=False):
                self.gui_plot_angles = gui.add_uplot(
                    data=(np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2)),
                    series=(
                        viser.uplot.Series(label="t"),
                        viser.uplot.Series(label="u [deg]", stroke="#1f77b4", width=2),
                        viser.uplot.Series(label="v [deg]", stroke="#d62728", width=2),
                        viser.uplot.Series(label="α [deg]", stroke="#2ca02c", width=2),
                    ),
                    title="u, v, α against t",
                    aspect=1.6,
                    scales={"x": viser.uplot.Scale(time=False)},
                )
                self.gui_plot_energy = gui.add_uplot(
                    data=(np.zeros(2), np.zeros(2)),
                    series=(
                        viser.uplot.Series(label="t"),
                        viser.uplot.Series(label="(E - E0)/|E0|", stroke="#9467bd", width=2),
                    ),
                    title="relative energy drift",
                    aspect=1.6,
                    scales={"x": viser.uplot.Scale(time=False)},
                )
        with tabs.add_tab("Paper"):
            self.paper_panel = PaperPanel(gui)
        with tabs.add_tab("Export"):
            gui.add_markdown(
                "Download the current trajectory (columns t, u, v, alpha, beta, lam, p_u, p_v, p_alpha, "
                "p_beta, p_lam, pos_x, pos_y, pos_z, energy; angles in radians) or the current constants "
                "as a preset file, which `geodetics ... --preset FILE` and this viewer can reopen."
            )
            self.gui_export_csv = gui.add_button("Download trajectory (CSV)")
            self.gui_export_csv.on_click(self._clicker("export_csv"))
            self.gui_export_preset = gui.add_button("Download preset (TOML)")
            self.gui_export_preset.on_click(self._clicker("export_preset"))
        self._apply_model_enabling()

    def _apply_model_enabling(self) -> None:
        gyro = self.values["model"] == "gyroscope"
        for key in INCOMPRESSIBLE_ONLY:
            self.gui_controls[key].disabled = gyro

    # -- scene ---------------------------------------------------------------------------
    def _build_scene(self) -> None:
        scene = self.client.scene
        R = self.motion.setup.R
        scene.set_up_direction("+z")
        scene.configure_default_lights(True, cast_shadow=False)
        scene.add_light_directional(
            "/lights/key", color=(255, 250, 240), intensity=1.2, wxyz=_look_quat((1.0, -0.6, 0.8))
        )
        mesh = sphere_mesh(1.0)
        self.h_sphere = scene.add_mesh_simple(
            "/sphere/surface",
            mesh.vertices,
            mesh.faces,
            color=(150, 185, 230),
            opacity=0.35,
            side="double",
            scale=R,
            cast_shadow=False,
            receive_shadow=False,
        )
        g = graticule(1.0)
        self.h_grat = {
            "parallels": scene.add_line_segments(
                "/sphere/parallels", g["parallels"], (110, 120, 140), thickness=0.003, scale=R
            ),
            "meridians": scene.add_line_segments(
                "/sphere/meridians", g["meridians"], (110, 120, 140), thickness=0.003, scale=R
            ),
            "equator": scene.add_line_segments(
                "/sphere/equator", g["equator"], (230, 120, 30), thickness=0.007, scale=R
            ),
            "prime": scene.add_line_segments("/sphere/prime", g["prime"], (60, 60, 60), thickness=0.006, scale=R),
        }
        self.h_north = scene.add_icosphere("/sphere/north_pole", radius=0.03, color=(30, 90, 220), position=(0, 0, R))
        self.h_south = scene.add_icosphere("/sphere/south_pole", radius=0.03, color=(220, 40, 40), position=(0, 0, -R))
        self.h_label_n = scene.add_label("/sphere/north_pole/label", "N (u = 0)", position=(0.0, 0.0, 0.08))
        self.h_label_s = scene.add_label("/sphere/south_pole/label", "S (u = π)", position=(0.0, 0.0, -0.08))
        self.h_reference = scene.add_line_segments(
            "/reference", self.motion.reference_segments(), (20, 20, 20), thickness=0.006
        )
        verts, faces = disc_mesh()
        self.h_body = scene.add_frame("/body", show_axes=False)
        self.h_disc = scene.add_mesh_simple(
            "/body/disc", verts, faces, color=(250, 200, 60), side="double", scale=(0.1, 0.1, 1.0)
        )
        self.h_spokes = scene.add_line_segments(
            "/body/spokes",
            np.zeros((2, 2, 3)),
            np.array([[[220, 30, 30]] * 2, [[30, 150, 40]] * 2], dtype=np.uint8),
            thickness=0.006,
        )
        self.h_ghost = scene.add_frame("/ghost", show_axes=False)
        self.h_ghost_disc = scene.add_mesh_simple(
            "/ghost/disc", verts, faces, color=(90, 95, 115), side="double", opacity=0.8, scale=(0.08, 0.08, 1.0)
        )
        self.h_ghost_spoke = scene.add_line_segments("/ghost/spoke", np.zeros((1, 2, 3)), (40, 40, 50), thickness=0.005)

    # -- the loop ------------------------------------------------------------------------
    def _loop(self) -> None:
        period = 1.0 / self.fps
        next_t = last = time.perf_counter()
        while not self._stop.is_set():
            now = time.perf_counter()
            self._tick(min(now - last, 0.1))  # playback follows the wall clock
            last = now
            next_t += period
            delay = next_t - time.perf_counter()
            if delay < -period:  # fell behind: do not try to catch up
                next_t = time.perf_counter()
                delay = 0.0
            if self._wake.wait(max(delay, 0.001)):  # a change came in: handle it without waiting
                self._wake.clear()
                next_t = time.perf_counter()

    def _guarded(self, stage: str, fn: Any, *args: Any) -> None:
        """Run one stage of a frame; an error is reported and the other stages still run
        (a control value, or a bug in one part, must never stop the animation)."""
        try:
            fn(*args)
        except Exception as err:
            self.errors.append(f"{stage}: " + "".join(traceback.format_exception_only(err)).strip())
            self._set_status(f"**Problem:** internal error in {stage}, last valid motion kept: {err}")

    def _tick(self, dt: float) -> None:
        """One frame: apply the recorded changes, advance playback by dt (seconds), draw."""
        with self._lock:
            changes, self._pending = self._pending, {}
            since, self._pending_since = self._pending_since, None
        if changes:
            self._guarded("applying a change", self._apply, changes, since)
        self._guarded("the Paper tab", self._update_paper_tab)
        self._guarded("the ensemble", self._poll_ensemble)
        if self.playing:
            self.t_play += dt * self.speed
            if self.t_play > self.motion.t1:
                self.t_play = self.motion.t0
                self._hide_trails()
        self._guarded("drawing", self._draw)

    def _apply(self, changes: dict[str, Any], since: float | None) -> None:
        rebuild = False
        if "preset" in changes:
            title = changes.pop("preset")
            preset = next((p for p in self.presets.values() if p.title == title), None)
            if preset is not None:
                self._load_setup(preset.setup)
                self.preset = preset
                self.gui_explanation.content = preset.explanation
                self.eps = preset.body_size
                self._put(self.gui_eps, "eps", preset.body_size)
                rebuild = True
        if "model" in changes:
            self.values["model"] = changes.pop("model")
            self._apply_model_enabling()
            if self.values["model"] == "gyroscope":
                self._sync_split_from_C3()
            rebuild = True
        for key in list(changes):
            if key not in CONTROLS:
                continue
            value = changes.pop(key)
            try:
                self.values[key] = check_value(key, value)
            except ValueError as err:
                self._set_status(f"**Problem:** refused: {err}. Kept {CONTROLS[key][0]} = {self.values[key]:g}.")
                self._put(self.gui_controls[key], key, float(self.values[key]))
                continue
            if self.values["model"] == "gyroscope" and key == "split":
                self._sync_C3_from_split()
            elif self.values["model"] == "gyroscope" and key in ("C3", "C1", "m", "R", "I"):
                self._sync_split_from_C3()
            rebuild = True
        self._apply_playback(changes)
        if rebuild:
            self._rebuild(since)

    def _apply_playback(self, changes: dict[str, Any]) -> None:
        for key, value in changes.items():
            if key == "play":
                self.playing = not self.playing
                self.gui_play.label = "Pause" if self.playing else "Play"
            elif key == "step":
                self.playing = False
                self.gui_play.label = "Play"
                self.t_play = min(self.t_play + (self.motion.t1 - self.motion.t0) / 200.0, self.motion.t1)
            elif key == "reset":
                self.t_play = self.motion.t0
                self._hide_trails()
            elif key == "time":
                self.t_play = self._checked_display("Time", value, (self.motion.t0, self.motion.t1), self.t_play)
                self._hide_trails()
            elif key == "speed":
                self.speed = self._checked_display("Speed", value, DISPLAY_RANGES["speed"], self.speed)
            elif key == "eps":
                self.eps = self._checked_display("Body size", value, DISPLAY_RANGES["eps"], self.eps)
            elif key == "trail":
                self.trail_length = self._checked_display(
                    "Trail length", value, DISPLAY_RANGES["trail"], self.trail_length
                )
                self._clear_trails()
            elif key == "export_csv":
                self._export_csv()
            elif key == "export_preset":
                self._export_preset()
            elif key == "ensemble":
                self.ens_on = bool(value)
                self._put(self.gui_ens, "ensemble", self.ens_on)
                if self.ens_on:
                    self._submit_ensemble()
                else:
                    self.ens_view.hide()
                    self.gui_ens_summary.content = "Off."
            elif key == "ens_n":
                n = self._checked_display("Bodies", value, DISPLAY_RANGES["ens_n"], self.ens_n)
                if round(n) != self.ens_n:
                    self.ens_n = round(n)
                    self._submit_ensemble()
                self._put(self.gui_ens_n, "ens_n", self.ens_n)
            elif key == "ens_spread":
                x = self._checked_display("Spread", value, DISPLAY_RANGES["ens_spread"], self.ens_spread)
                if x != self.ens_spread:
                    self.ens_spread = x
                    self._submit_ensemble()
                self._put(self.gui_ens_spread, "ens_spread", self.ens_spread)
            elif key == "ghost":
                self.show_ghost = bool(value)
            elif key == "reference":
                self.show_reference = bool(value)
                self.h_reference.visible = self.show_reference

    # -- ensemble ------------------------------------------------------------------------
    def _submit_ensemble(self) -> None:
        """Compute the ensemble of the current motion in the background (if the mode is on)."""
        if not self.ens_on:
            return
        self._ens_gen += 1
        m = self.motion
        self.ens_data = None  # the old bodies belong to other constants: hide them meanwhile
        self.ens_view.hide()
        self.gui_ens_summary.content = f"Computing {self.ens_n} bodies…"
        fut = _WORKERS.submit(compute_ensemble, m.setup, m.t0, m.t1, self.ens_n, self.ens_spread)
        self._ens_job = (self._ens_gen, fut)

    def _poll_ensemble(self) -> None:
        if self._ens_job is None or not self._ens_job[1].done():
            return
        gen, fut = self._ens_job
        self._ens_job = None
        if gen != self._ens_gen or not self.ens_on:
            return
        try:
            data = fut.result()
        except ValueError as err:
            self.gui_ens_summary.content = f"**Problem:** {err}"
            return
        self.ens_data = data
        lost = data.n - int(data.alive[-1])
        k = max(1, data.t.size // 200)
        self.gui_ens_plot.data = (data.t[::k], data.spread_deg[::k])
        self.gui_ens_summary.content = (
            f"{data.n} bodies, spread {self.ens_spread:g}: RMS angle from their mean "
            f"{data.spread_deg[0]:.2f}° at t = {data.t[0]:.3g}, {data.spread_deg[-1]:.2f}° at "
            f"t = {data.t[-1]:.3g} (max {data.spread_deg.max():.2f}°)"
            + (f"; {lost} reached a singularity (collapse or pole) and are hidden" if lost else "")
            + f"  \n<small>{data.method}</small>"
        )

    def _checked_display(self, label: str, value: Any, rng: tuple[float, float], old: float) -> float:
        try:
            x = float(value)
        except (TypeError, ValueError):
            x = math.nan
        if not (math.isfinite(x) and rng[0] <= x <= rng[1]):
            self._set_status(f"**Problem:** refused: {label} = {value!r} is outside [{rng[0]:g}, {rng[1]:g}]")
            return old
        return x

    def _sync_C3_from_split(self) -> None:
        setup = self._setup_from_values()
        c3 = setup.gyroscope_C3_for_split(self.values["split"])
        lo, hi = FIELD_RANGES["C3"]
        if lo <= c3 <= hi:
            self.values["C3"] = c3
            self._put(self.gui_controls["C3"], "C3", round(c3, 6))

    def _sync_split_from_C3(self) -> None:
        setup = self._setup_from_values()
        split = min(max(setup.gyroscope_split(), FIELD_RANGES["split"][0]), 1.0)
        self.values["split"] = split
        self._put(self.gui_controls["split"], "split", round(split, 6))

    def _setup_from_values(self) -> Setup:
        """The Setup of the current control values (each already range-checked)."""
        changes = {k: float(v) for k, v in self.values.items() if k in CONTROLS}
        keep = {k: getattr(self.preset.setup, k) for k in ("phase", "v0", "alpha0", "beta0", "t_start", "periods")}
        return Setup().with_(model=self.values["model"], **changes, **keep)

    def _load_setup(self, setup: Setup) -> None:
        self.values["model"] = setup.model
        self._put(self.gui_model, "model", setup.model)
        for key in CONTROLS:
            self.values[key] = getattr(setup, key)
            self._put(self.gui_controls[key], key, float(getattr(setup, key)))
        self._apply_model_enabling()

    def _rebuild(self, since: float | None) -> None:
        try:
            setup = self._setup_from_values()
            motion = compute_motion(setup, SAMPLES)
        except ValueError as err:
            self._set_status(f"**Problem:** {err}. The last valid motion stays on screen.")
            return
        old = self.motion
        self.motion = motion
        # keep the playback phase where it was (relative to the window)
        frac = (self.t_play - old.t0) / max(old.t1 - old.t0, 1e-12)
        self.t_play = motion.t0 + min(max(frac, 0.0), 1.0) * (motion.t1 - motion.t0)
        self._on_new_motion()
        if motion.setup.lam0 != self.values["lam0"]:  # moved to a reachable value: show it
            self.values["lam0"] = motion.setup.lam0
            self._put(self.gui_controls["lam0"], "lam0", round(motion.setup.lam0, 6))
        if motion.singular is not None:
            where = "up to" if motion.singular.t >= motion.t1 else "from just after"
            self._set_status(
                f"**Problem:** singular motion: {motion.singular}. Playing {where} t = {motion.singular.t:.6g}."
            )
        else:
            self._set_status_ok()
        if motion.note:
            self._set_status(self.status + f"  \nNote: {motion.note}.")
        self._new_motion_at = since

    def _on_new_motion(self) -> None:
        m = self.motion
        R = m.setup.R
        self._clear_trails()
        self.h_sphere.scale = R
        for h in self.h_grat.values():
            h.scale = R
        self.h_north.position = (0.0, 0.0, R)
        self.h_south.position = (0.0, 0.0, -R)
        self.h_reference.points = m.reference_segments().astype(np.float32) * (1.0 + LIFT / 2)
        self.h_reference.visible = self.show_reference
        self.gui_time.min = m.t0
        self.gui_time.max = m.t1
        tr = m.traj
        k = max(1, len(tr) // 300)
        self.gui_plot_angles.data = (tr.t[::k], np.degrees(tr.u[::k]), np.degrees(tr.v[::k]), np.degrees(tr.alpha[::k]))
        e = tr.energy
        e0 = m.constants.energy  # E of the state at t = 0 (eq55 / eq74)
        drift = (e - e0) / (abs(e0) if e0 != 0 else 1.0)
        self.gui_plot_energy.data = (tr.t[::k], drift[::k])
        c = m.constants
        lo, hi = m.x_range
        self.gui_orbit.content = (
            f"**Orbit** x ∈ [{lo:.4f}, {hi:.4f}] (u ∈ [{math.degrees(math.acos(-lo)):.2f}°, "
            f"{math.degrees(math.acos(-hi)):.2f}°]), period {m.period:.5g}  \n"
            f"E = {c.energy:.6g}, split {(c.split if c.energy else math.inf):.3f}, "
            f"C1 = {math.sqrt(max(c.C1sq, 0)):.4g}, "
            f"A1 = {c.A1:.4g}, A2 = {c.A2:.4g}, A3 = {c.A3:.4g}  \n"
            f"reference meridian v = {math.degrees(m.reference_v):.2f}°  \n"
            f"<small>{m.traj.method}</small>"
        )
        self._e0 = float(e0)
        self._energy = e
        # the Paper tab follows once the constants have stood still for a moment, in the
        # background, so that dragging a slider never waits for (or competes with) it
        self._paper_gen += 1
        self._paper_due = time.perf_counter() + PAPER_DELAY
        self._submit_ensemble()

    def _set_status(self, text: str) -> None:
        self.status = text
        self.gui_status.content = text

    def _set_status_ok(self) -> None:
        self._set_status(
            f"**OK** · {self.preset.title if self.motion.setup == self.preset.setup else 'custom constants'}"
        )

    # -- drawing -------------------------------------------------------------------------
    def _set(self, handle: Any, prop: str, value: Any) -> None:
        """Assign a handle property only when it changed (nothing is sent while paused)."""
        key = (id(handle), prop)
        old = self._last.get(key)
        if old is not None and np.array_equal(old, value):
            return
        self._last[key] = value
        setattr(handle, prop, value)

    def _draw(self) -> None:
        m = self.motion
        pose = m.pose(self.t_play)
        R = m.setup.R
        eps = self.eps * R
        z = -0.002 * R  # local z is -n: lift the spokes just above the disc
        with self.client.atomic():
            self._set(self.h_body, "position", pose.position * (1.0 + LIFT))
            self._set(self.h_body, "wxyz", quat_from_matrix(np.stack([pose.a1, pose.a2, pose.a3], axis=1)))
            self._set(self.h_disc, "scale", (eps * math.exp(pose.lam), eps * math.exp(-pose.lam), 1.0))
            ends = material_points_local(pose.beta, pose.lam, eps, np.array([0.0, 0.5 * math.pi]))
            spokes = np.zeros((2, 2, 3), dtype=np.float32)
            spokes[:, 0, :2], spokes[:, 1, :2] = -ends, ends
            spokes[:, :, 2] = z
            self._set(self.h_spokes, "points", spokes)
            ghost_on = self.show_ghost and m.ghost is not None
            self._set(self.h_ghost, "visible", ghost_on)
            if ghost_on:
                g = m.pose(self.t_play, ghost=True)
                self._set(self.h_ghost, "position", g.position * (1.0 + LIFT))
                self._set(self.h_ghost, "wxyz", quat_from_matrix(np.stack([g.a1, g.a2, g.a3], axis=1)))
                self._set(self.h_ghost_disc, "scale", (0.8 * eps, 0.8 * eps, 1.0))
                spoke = np.array([[[-0.8 * eps, 0, z], [0.8 * eps, 0, z]]], dtype=np.float32)
                self._set(self.h_ghost_spoke, "points", spoke)
            # the two trails grow on alternate frames (half the messages; a lag of one frame)
            if self.frames % 2 == 0 or not self._trail.handles:
                self._draw_trail(self._trail, m.trail_segments, m.trail_colors, pose.index, "/trail")
            if ghost_on and m.ghost_segments is not None:
                if self.frames % 2 == 1 or not self._ghost_trail.handles:
                    self._draw_trail(self._ghost_trail, m.ghost_segments, m.ghost_colors, pose.index, "/ghost_trail")
            elif self._ghost_trail.handles:
                self._clear_trail(self._ghost_trail)
            if self.ens_on and self.ens_data is not None:
                self.ens_view.draw(self.ens_data, self.t_play, eps)
            if self.frames % 3 == 0:
                self._put(self.gui_time, "time", round(self.t_play, 3))
                self._draw_readouts(pose)
        self.frames += 1
        if self._new_motion_at is not None:
            self.latencies.append(time.perf_counter() - self._new_motion_at)
            self._new_motion_at = None

    def _draw_trail(self, trail: _Trail, segs: np.ndarray, cols: np.ndarray, i: int, root: str) -> None:
        """The polyline through samples i - K .. i in chunks of CHUNK segments. A chunk has a
        fixed size and fixed colours; segments ahead of the head i collapse onto it, so that
        a growing chunk only resends its points (and only the live chunk changes)."""
        m = self.motion
        n_keep = int(self.trail_length / max((m.t1 - m.t0) / (len(m.traj) - 1), 1e-12))
        if n_keep < 1 or i < 1:
            for slot, h in trail.handles.items():
                if trail.owner.get(slot, -1) != -1:
                    h.visible = False
                    trail.owner[slot] = -1
            return
        n_slots = n_keep // CHUNK + 2
        if n_slots != trail.n_slots:
            self._clear_trail(trail)
            trail.n_slots = n_slots
        first = max(0, i - n_keep) // CHUNK
        last = (i - 1) // CHUNK  # segment k joins samples k and k + 1; segments < i are drawn
        wanted = {j % n_slots: j for j in range(first, last + 1)}
        for slot, h in trail.handles.items():
            if slot not in wanted and trail.owner.get(slot, -1) != -1:
                h.visible = False
                trail.owner[slot] = -1
        for slot, j in wanted.items():
            a, b = j * CHUNK, min((j + 1) * CHUNK, len(segs))
            head = min(i, b)  # segments a .. head - 1 are real
            fresh = trail.owner.get(slot) != j
            if not fresh and trail.filled.get(slot) == head:
                continue
            pts = np.empty((CHUNK, 2, 3), dtype=np.float32)
            pts[: b - a] = segs[a:b]
            pts[head - a :] = segs[head - 1, 1]  # collapse the segments ahead of the head
            h = trail.handles.get(slot)
            if h is None:
                c = np.empty((CHUNK, 2, 3), dtype=np.uint8)
                c[: b - a] = cols[a:b]
                c[b - a :] = cols[b - 1, 1]
                trail.handles[slot] = self.client.scene.add_line_segments(
                    f"{root}/s{slot}", pts, c, thickness=0.014 * m.setup.R
                )
            else:
                h.points = pts
                if fresh:
                    c = np.empty((CHUNK, 2, 3), dtype=np.uint8)
                    c[: b - a] = cols[a:b]
                    c[b - a :] = cols[b - 1, 1]
                    h.colors = c
                    h.visible = True
            trail.owner[slot] = j
            trail.filled[slot] = head

    def _clear_trail(self, trail: _Trail) -> None:
        """Remove every handle (a new motion or a new trail length)."""
        for h in trail.handles.values():
            h.remove()
        trail.handles.clear()
        trail.owner.clear()
        trail.filled.clear()
        trail.n_slots = 0

    def _hide_trails(self) -> None:
        """Hide the trails' chunks without removing them (wrap-around, scrubbing)."""
        for trail in (self._trail, self._ghost_trail):
            for slot, h in trail.handles.items():
                if trail.owner.get(slot, -1) != -1:
                    h.visible = False
                    trail.owner[slot] = -1

    def _clear_trails(self) -> None:
        self._clear_trail(self._trail)
        self._clear_trail(self._ghost_trail)

    def _draw_readouts(self, pose: Any) -> None:
        tr = self.motion.traj
        i = pose.index
        x = -math.cos(tr.u[i])
        e = float(self._energy[i])
        drift = (e - self._e0) / (abs(self._e0) if self._e0 else 1.0)
        model = self.motion.setup.model
        rows = [
            f"t = {pose.t:.3f} &nbsp; x = −cos u = {x:+.4f}",
            f"u = {math.degrees(tr.u[i]):.2f}° &nbsp; v = {math.degrees(tr.v[i]):.2f}° "
            f"&nbsp; α = {math.degrees(tr.alpha[i]):.2f}°",
        ]
        if model == "incompressible":
            rows.append(f"β = {math.degrees(tr.beta[i]):.2f}° &nbsp; λ = {tr.lam[i]:.4f}")
        rows.append(f"E = {e:.8g} (drift {drift:+.1e})")
        mom = f"p_v = {tr.p_v[i]:.6g}, p_α = {tr.p_alpha[i]:.6g}"
        if model == "incompressible":
            mom += f", p_β = {tr.p_beta[i]:.6g}"
        rows.append(mom + " (drift 0: exact constants)")
        self.gui_readout.content = "  \n".join(rows)

    def _update_paper_tab(self) -> None:
        job = self._paper_job
        if job is not None and job[1].done():
            self._paper_job = None
            gen, future = job
            if gen == self._paper_gen:  # not superseded by a newer motion meanwhile
                try:
                    self.paper_panel.show(future.result())
                except Exception as err:  # the Paper tab must not take the session down
                    self.errors.append(f"paper tab: {err}")
        if self._paper_job is None and self._paper_due is not None and time.perf_counter() >= self._paper_due:
            self._paper_due = None
            future = _WORKERS.submit(compute_paper_content, self.motion.setup, self.presets["paper"].setup)
            self._paper_job = (self._paper_gen, future)

    # -- export ------------------------------------------------------------------------
    def _export_csv(self) -> None:
        name = f"geodetics-{self.preset.name if self.motion.setup == self.preset.setup else 'custom'}.csv"
        content = trajectory_bytes(self.motion.traj, ".csv")
        self._send(name, content)

    def _export_preset(self) -> None:
        setup = self.motion.setup
        same = setup == self.preset.setup
        title = self.preset.title if same else f"Custom case (from the viewer, based on '{self.preset.title}')"
        explanation = self.preset.explanation if same else "Constants set in the geodetics viewer."
        content = preset_to_toml(setup, title, explanation, body_size=self.eps).encode()
        self._send("geodetics-preset.toml", content)

    def _send(self, name: str, content: bytes) -> None:
        self.downloads.append((name, content))
        self.client.send_file_download(name, content, save_immediately=True)
        self._set_status(self.status.split("  \nExported")[0] + f"  \nExported {name} ({len(content)} bytes).")

    # -- for tests and benchmarks ----------------------------------------------------------
    def set_control(self, key: str, value: Any) -> None:
        """Record a control change as if it came from the browser."""
        self._record(key, value)


_HINTS = {
    "split": "translational share E_tr / E of the energy (section 6); tied to C3 for the gyroscope (eq78)",
    "C1": "translational constant, E_tr = C1² / (2 m R²) (eq61)",
    "C2": "p_v = m C2",
    "C3": "p_α = I C3 (spin)",
    "C4": "p_β = I C4",
    "lam0": "initial deformation λ (semi-axes e^±λ)",
}


def _look_quat(direction: tuple[float, float, float]) -> tuple[float, float, float, float]:
    """A quaternion turning -z towards ``direction`` (for a directional light)."""
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    z = -d
    x = np.cross((0.0, 0.0, 1.0), z)
    if np.linalg.norm(x) < 1e-9:
        x = np.array([1.0, 0.0, 0.0])
    x = x / np.linalg.norm(x)
    y = np.cross(z, x)
    q = quat_from_matrix(np.stack([x, y, z], axis=1))
    return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))
