"""``relcourse render SCENE --view camera``: ray-traced pictures and films of any preset.

The PNG is exactly the renderer's image (same pixels as relcourse.plotting.camera_frames),
of the requested --size; --effects and --texture take effect; a film is streamed (at most
two rendered frames exist at any moment, whatever the number of frames) with one exposure
and a progress bar; scenes the renderer cannot draw end in one line on stderr, exit 2.
"""

import dataclasses
import gc
import weakref

import numpy as np
import pytest
from PIL import Image

import relcourse as rc
from relcourse import render as rr
from relcourse import scenes, shapes
from relcourse.cli import main
from relcourse.plotting import camera_frames
from relcourse.plotting.camera import camera_panels, write_frames


def _pixels(path):
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"))


def test_png_is_the_rendered_image_at_the_requested_size(tmp_path, capsys):
    out = tmp_path / "cube.png"
    assert main(["render", "terrell_cube", "--view", "camera", "--effects", "all",
                 "--texture", "checker", "--size", "64x48", "--t-obs", "0", "--out",
                 str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    got = _pixels(out)
    assert got.shape == (48, 64, 3)
    want = next(camera_frames("terrell_cube", [0.0], size=(64, 48), effects="all",
                              texture="checker"))
    assert np.array_equal(got, np.asarray(want.to_pil()))
    assert want.hit.mean() > 0.1 and got[want.hit].max() > 20     # the cube is there


def test_png_of_several_times_has_one_panel_each(tmp_path):
    out = tmp_path / "globe.png"
    assert main(["render", "terrell_globe", "--view", "camera", "--size", "40x30", "--out",
                 str(out)]) == 0
    s = scenes.get("terrell_globe")
    want = camera_panels(list(camera_frames(s, size=(40, 30))),
                         [f"t_obs = {t:.4g} s" for t in s.t_obs])
    assert np.array_equal(_pixels(out), np.asarray(want))


def test_effects_and_texture_take_effect(tmp_path):
    pics = {}
    for eff, tex in [("geometry", "checker"), ("all", "checker"), ("geometry", "solid")]:
        out = tmp_path / f"{eff}_{tex}.png"
        assert main(["render", "terrell_cube", "--view", "camera", "--t-obs", "0",
                     "--size", "48x36", "--effects", eff, "--texture", tex, "--out",
                     str(out)]) == 0
        pics[eff, tex] = _pixels(out).astype(int)
    # Doppler colour and searchlight: the receding cube (D < 1) is darker
    assert pics["all", "checker"].sum() < 0.6 * pics["geometry", "checker"].sum()
    # a solid texture has fewer distinct colours than a checkerboard
    n_colours = {k: len(np.unique(v.reshape(-1, 3), axis=0)) for k, v in pics.items()}
    assert n_colours["geometry", "solid"] < n_colours["geometry", "checker"]


def test_svg_is_a_figure_with_angle_axes(tmp_path):
    out = tmp_path / "street.svg"
    assert main(["render", "street_flight", "--view", "camera", "--t-obs", "10",
                 "--size", "60x30", "--out", str(out)]) == 0
    text = out.read_text()
    assert text.count("<image") == 1                  # the ray-traced picture
    assert text.count("<path") > 10                   # and the axes around it


def test_gif_streams_frames_with_a_progress_bar(tmp_path, capsys):
    out = tmp_path / "rocket.gif"
    assert main(["render", "rocket_horizon", "--view", "camera", "--size", "48x36",
                 "--t-obs", "-0.9", "4", "--frames", "5", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "rendering frames" in err and "5/5" in err
    with Image.open(out) as im:
        assert im.n_frames == 5 and im.size == (48, 36)


def test_a_film_holds_at_most_two_rendered_frames(tmp_path, monkeypatch):
    # Count the rendered images alive each time a new one is rendered: streaming keeps it
    # at two (the one being written, the new one) for any number of frames.
    original = rr.render
    alive = weakref.WeakSet()
    counts = []

    def counting(*args, **kwargs):
        gc.collect()
        counts.append(len(alive))
        img = original(*args, **kwargs)
        alive.add(img)
        return img

    monkeypatch.setattr(rr, "render", counting)
    for n in (3, 12):
        counts.clear()
        out = tmp_path / f"film{n}.gif"
        assert main(["render", "terrell_cube", "--view", "camera", "--size", "32x24",
                     "--frames", str(n), "--quiet", "--out", str(out)]) == 0
        assert len(counts) == n and max(counts) <= 1, counts
        with Image.open(out) as im:
            assert im.n_frames == n


def test_write_frames_keeps_no_frame(tmp_path):
    refs, held = [], []

    def frames():
        for k in range(20):
            gc.collect()
            held.append(sum(r() is not None for r in refs))
            f = Image.new("RGB", (16, 12), (10 * k, 0, 0))
            refs.append(weakref.ref(f))
            yield f

    assert write_frames(frames(), tmp_path / "a.gif", fps=10) == 20
    assert max(held) <= 1
    with Image.open(tmp_path / "a.gif") as im:
        assert im.n_frames == 20


def test_mp4(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    out = tmp_path / "globe.mp4"
    assert main(["render", "terrell_globe", "--view", "camera", "--size", "33x25",
                 "--frames", "3", "--quiet", "--out", str(out)]) == 0
    head = out.read_bytes()[:12]
    assert head[4:8] == b"ftyp"


@pytest.mark.parametrize("argv, match", [
    (["fig10_rod"], "the camera view ray-traces surfaces, and its body 'rod' has none"),
    (["fig32_cutoff_sphere"], "a Born-rigid body exists only where 1 + alpha"),
    (["terrell_cube", "--size", "8x8"], "--size: must be WIDTHxHEIGHT in pixels, each from 16"),
    (["terrell_cube", "--size", "64"], "--size: must be WIDTHxHEIGHT"),
    (["terrell_cube", "--effects", "sparkle"], "--effects: invalid choice"),
    (["terrell_cube", "--texture", "marble"], "--texture: invalid choice"),
])
def test_bad_camera_renders_are_one_line_exit_2(argv, match, tmp_path, capsys):
    out = tmp_path / "x.png"
    assert main(["render", *argv[:1], "--view", "camera", *argv[1:], "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and match in err and "Traceback" not in err, err
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_camera_options_belong_to_the_camera_view(tmp_path, capsys):
    assert main(["render", "fig05_sphere", "--view", "shape", "--size", "64x64", "--out",
                 str(tmp_path / "x.png")]) == 2
    assert "--size: only for --view camera" in capsys.readouterr().err


def test_a_motion_the_renderer_cannot_draw_is_one_line(monkeypatch, tmp_path, capsys):
    s = scenes.get("sec31_bell_spaceships")
    cube = dataclasses.replace(s, name="bell_cube", body=shapes.cube)
    monkeypatch.setattr(scenes, "_REGISTRY", {**scenes._REGISTRY, "bell_cube": cube})
    assert isinstance(cube.motion, rc.EqualAcceleration)
    assert main(["render", "bell_cube", "--view", "camera", "--out",
                 str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "draws inertial and Born-rigid bodies exactly, not EqualAcceleration" in err
