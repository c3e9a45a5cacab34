"""The object (iauv_common.object_model, Table 8): its derived values and the checks of its file."""

from __future__ import annotations

import math

import pytest
from iauv_common.object_model import ObjectModel
from pydantic import ValidationError

from tests.support.configuration import object_model


def test_table_8s_cylinder_weighs_its_density_times_its_volume() -> None:
    obj = object_model()
    assert obj.volume == pytest.approx(math.pi * obj.radius**2 * obj.length)
    assert obj.mass == pytest.approx(obj.density * obj.volume, rel=1e-3)
    transverse, _, axial = obj.inertia
    assert axial == pytest.approx(0.5 * obj.mass * obj.radius**2)
    assert transverse == pytest.approx(obj.mass * (3 * obj.radius**2 + obj.length**2) / 12)
    assert obj.markers.position_array.shape == (len(obj.markers.names), 3)


@pytest.mark.parametrize(
    "change, message",
    [
        ({"mass": 1.0}, "does not match density x volume"),
        ({"markers": {"hues": [0, 30, 60, 200, 120, 150, 10, 90]}}, "OpenCV hues"),
        ({"markers": {"names": ["a", "b", "c", "d"]}}, "one entry per marker"),
    ],
)
def test_an_inconsistent_object_is_refused(change: dict, message: str) -> None:
    good = object_model().model_dump()
    bad = {**good, **{k: {**good[k], **v} if isinstance(v, dict) else v for k, v in change.items()}}
    with pytest.raises(ValidationError, match=message):
        ObjectModel.model_validate(bad)
