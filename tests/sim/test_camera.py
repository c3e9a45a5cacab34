"""The eye-in-hand camera renderer: markers where the pinhole model puts them, visibility, speed-free."""

from __future__ import annotations

import math

import numpy as np
import pytest

from iauv_perception.marker_detection import detect_markers
from iauv_sim.sensors.camera import CameraRenderer, intrinsics
from tests.support.camera_views import look_at, scene
from tests.support.configuration import object_model, simulator


@pytest.fixture(scope="module")
def setup() -> tuple:
    obj = object_model()
    config = simulator().sensors.camera
    return obj, config, CameraRenderer(config, obj.markers)


def projected_markers(obj, config, camera_pose: np.ndarray, object_pose: np.ndarray) -> dict[str, np.ndarray]:
    """Pinhole projection of every marker centre facing the camera, with the CameraInfo intrinsics."""
    k = intrinsics(config)
    result = {}
    for name, position, normal in zip(
        obj.markers.names, obj.markers.position_array, obj.markers.normal_array, strict=True
    ):
        world = object_pose[:3, :3] @ position + object_pose[:3, 3]
        if (object_pose[:3, :3] @ normal) @ (camera_pose[:3, 3] - world) <= 0.0:
            continue
        camera = camera_pose[:3, :3].T @ (world - camera_pose[:3, 3])
        pixel = k @ (camera / camera[2])
        result[name] = pixel[:2]
    return result


@pytest.mark.parametrize(
    "eye",
    [np.array([0.0, 0.0, 0.4]), np.array([-0.35, 0.05, 0.3]), np.array([-0.3, -0.3, 0.45]), np.array([0.5, 0.2, 0.35])],
)
def test_markers_appear_within_half_a_pixel_of_their_projection(setup, eye: np.ndarray) -> None:
    obj, config, renderer = setup
    object_pose = np.eye(4)
    camera_pose = look_at(eye, np.zeros(3))
    image = renderer.render(scene(obj, camera_pose, object_pose), np.random.default_rng(0))
    assert image.shape == (config.height, config.width, 3) and image.dtype == np.uint8
    expected = projected_markers(obj, config, camera_pose, object_pose)
    found = {m.name: np.array([m.u, m.v]) for m in detect_markers(image, obj.markers.names, obj.markers.hues)}
    assert set(found) == set(expected)
    assert len(expected) >= 4
    for name, pixel in expected.items():
        assert np.linalg.norm(found[name] - pixel) < 0.5, name


def test_markers_on_faces_turned_away_are_not_drawn(setup) -> None:
    obj, config, renderer = setup
    camera_pose = look_at(np.array([0.4, 0.0, 0.0]), np.zeros(3))  # side view along -x
    image = renderer.render(scene(obj, camera_pose, np.eye(4)), np.random.default_rng(0))
    found = {m.name for m in detect_markers(image, obj.markers.names, obj.markers.hues)}
    assert found == {"side_45", "side_315"}  # the two side markers facing +x; the top is edge-on


def test_pixel_noise_has_the_configured_sigma(setup) -> None:
    obj, config, _ = setup
    noisy = CameraRenderer(
        config.model_copy(update={"pixel_noise_sigma": 4.0}),
        obj.markers,
    )
    clean = CameraRenderer(config, noisy.markers)
    pose = look_at(np.array([0.0, 0.0, 0.4]), np.zeros(3))
    difference = noisy.render(scene(obj, pose, np.eye(4)), np.random.default_rng(5)).astype(float) - clean.render(
        scene(obj, pose, np.eye(4)), np.random.default_rng(5)
    ).astype(float)
    interior = difference[20:-20, 20:-20]  # away from clipping at 0 and 255 there is none in this scene
    assert interior.std() == pytest.approx(4.0, rel=0.05)


def test_pixel_noise_saturates_at_black_and_white(setup) -> None:
    """Noise pushes a grey level past 0 or 255 to 0 or 255 (saturation), never round to the other end."""
    obj, config, _ = setup
    noisy = CameraRenderer(config.model_copy(update={"pixel_noise_sigma": 300.0}), obj.markers)
    image = noisy.render(
        scene(obj, look_at(np.array([0.0, 0.0, 0.4]), np.zeros(3)), np.eye(4)), np.random.default_rng(5)
    )
    saturated = np.mean((image == 0) | (image == 255))
    # grey levels of 60-200 and sigma 300: over half the values leave [0, 255]; wrapped, 2 in 256 would be 0 or 255
    assert saturated > 0.5
    assert 0.2 < np.mean(image == 0) < 0.8 and 0.2 < np.mean(image == 255) < 0.8


def test_the_floor_is_a_checkerboard_of_ten_centimetre_squares(setup) -> None:
    """Looking straight down, the centre of each 10 cm square of the floor has one of the two shades of sand,
    alternating from square to square; looking straight up there is only water, brightest at the centre."""
    obj, config, renderer = setup
    floor_z = scene(obj, np.eye(4), np.eye(4)).floor_z
    down = look_at(np.array([0.02, 0.03, floor_z + 0.8]), np.array([0.02, 0.03, floor_z]))
    image = renderer.background(scene(obj, down, np.eye(4)))
    k = intrinsics(config)
    sand = np.array([186.0, 168.0, 120.0])
    for i in range(-1, 2):
        for j in range(-1, 2):
            centre = np.array([0.05 + 0.1 * i, 0.05 + 0.1 * j, floor_z])
            camera = down[:3, :3].T @ (centre - down[:3, 3])
            u, v = (k @ (camera / camera[2]))[:2]
            shade = 0.8 + 0.12 * ((i + j) % 2)
            assert np.abs(image[round(v), round(u)].astype(float) - shade * sand).max() <= 1.0, (i, j)
    up = look_at(np.array([0.0, 0.0, 0.5]), np.array([0.0, 0.0, 1.5]))
    sky = renderer.background(scene(obj, up, np.eye(4)))
    water = np.array(config.water_colour, dtype=float)
    centre = sky[config.height // 2, config.width // 2].astype(float)
    assert np.abs(centre - water).max() <= 1.0  # straight up: the water's own colour (elevation 1)
    assert (sky[0, 0].astype(float) < centre).all()  # a corner looks less steeply up: darker


def test_attenuation_fades_distant_colours_towards_the_water(setup) -> None:
    obj, config, _ = setup
    murky = CameraRenderer(config.model_copy(update={"attenuation": True}), obj.markers)
    near_pose, far_pose = (look_at(np.array([0.0, 0.0, d]), np.zeros(3)) for d in (0.3, 3.0))
    centre = (config.height // 2, config.width // 2)
    near = murky.render(scene(obj, near_pose, np.eye(4)), np.random.default_rng(0))[centre].astype(float)
    far = murky.render(scene(obj, far_pose, np.eye(4)), np.random.default_rng(0))[centre].astype(float)
    water = np.array(config.water_colour, dtype=float)
    assert np.linalg.norm(far - water) < np.linalg.norm(near - water)
    assert math.isfinite(float(far.sum()))


def test_an_outage_covers_its_window_of_sim_time_only(setup) -> None:
    _, config, _ = setup
    assert not any(config.out(t) for t in (0.0, 5.0, 100.0))  # the shipped camera never fails
    failing = config.model_copy(update={"outage_start": 4.0, "outage_duration": 2.0})
    assert [failing.out(t) for t in (3.99, 4.0, 5.99, 6.0)] == [False, True, True, False]
