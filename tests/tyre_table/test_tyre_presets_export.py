"""Shipped presets, tyre/rig files, and the axle stiffness written for the cornering lab."""

import math
import warnings

import pytest

from vdlab import cornering
from vdlab.errors import InputFileError
from vdlab.tyre_table import (
    TableFileWarning,
    list_presets,
    load_preset,
    load_rig_preset,
    read_rig_file,
    read_tyre_file,
    save_axle_stiffness,
    vehicle_text_with_axle_stiffness,
)


def test_presets_load_and_say_what_they_are():
    assert "passenger-tyre" in list_presets("tyre")
    assert "paper-rig" in list_presets("rig")
    rig = load_rig_preset()
    # pins given in degrees in the file, radians inside
    assert rig.slip_pin_spacing == pytest.approx(math.radians(0.5))
    assert rig.section.shape == "hollow"
    assert load_preset().name == "passenger-tyre"


def test_tyre_and_rig_files_read_from_disk(tmp_path):
    tyre_file = tmp_path / "t.toml"
    tyre_file.write_text(
        'kind = "tyre"\nbase = "passenger-tyre"\nfriction_coefficient = 0.7\n'
        'pressure_distribution = "uniform"\n'
    )
    tyre = read_tyre_file(tyre_file)
    assert tyre.friction_coefficient == 0.7 and tyre.pressure_distribution == "uniform"
    # the rest is the base preset's, and the file's tyre is not labelled as the preset
    assert tyre.unloaded_radius == load_preset("passenger-tyre").unloaded_radius
    assert tyre.name == ""
    rig_file = tmp_path / "r.toml"
    rig_file.write_text(
        'kind = "rig"\nbase = "paper-rig"\ngauge_height = 0.5\n'
        '[section]\nshape = "solid"\nwidth = 0.05\ndepth = 0.05\n'
    )
    rig = read_rig_file(rig_file)
    assert rig.gauge_height == 0.5 and rig.section.shape == "solid"


def test_presets_state_every_key():
    # a preset that left a key out would warn here: the presets are the files users copy
    with warnings.catch_warnings():
        warnings.simplefilter("error", TableFileWarning)
        for name in list_presets():
            load_preset(name)


def test_a_file_without_base_lists_every_key_it_left_out(tmp_path):
    tyre_file = tmp_path / "t.toml"
    tyre_file.write_text('kind = "tyre"\nfriction_coefficient = 0.7\n')
    with pytest.warns(TableFileWarning) as caught:
        tyre = read_tyre_file(tyre_file)
    message = str(caught[0].message)
    # 10 fields: the file gives one; name, pressure_exponent and pressure_profile are
    # optional (a label; shapes the parabolic distribution does not read): 7 left out
    assert "leaves out 7 value(s), taken from the passenger-tyre preset" in message
    assert "unloaded_radius" in message and "t.toml" in message
    assert "friction_coefficient" not in message
    assert 'base = "passenger-tyre"' in message
    preset = load_preset("passenger-tyre")
    assert tyre.bristle_stiffness == preset.bristle_stiffness
    assert tyre.carcass_lateral_stiffness == preset.carcass_lateral_stiffness
    rig_file = tmp_path / "r.toml"
    rig_file.write_text('kind = "rig"\ngauge_height = 0.5\n[section]\nshape = "solid"\n')
    with pytest.warns(TableFileWarning) as caught:
        read_rig_file(rig_file)
    message = str(caught[0].message)
    # 16 rig fields less name, the section table and gauge_height: 13, plus the solid
    # section's width and depth (a solid post has no wall thickness to leave out)
    assert "leaves out 15 value(s)" in message
    rig_file.write_text('kind = "rig"\n')
    # 14 fields and the whole [section] table
    with pytest.warns(TableFileWarning, match="leaves out 15 value"):
        read_rig_file(rig_file)


def test_a_rigid_carcass_is_written_as_rigid(tmp_path):
    tyre_file = tmp_path / "t.toml"
    tyre_file.write_text(
        'kind = "tyre"\nbase = "passenger-tyre"\ncarcass_lateral_stiffness = "rigid"\n'
    )
    assert read_tyre_file(tyre_file).carcass_lateral_stiffness is None
    tyre_file.write_text(
        'kind = "tyre"\nbase = "passenger-tyre"\ncarcass_lateral_stiffness = "stiff"\n'
    )
    with pytest.raises(InputFileError, match="'stiff'; give a stiffness"):
        read_tyre_file(tyre_file)
    tyre_file.write_text('kind = "tyre"\nbase = "winter-tyre"\n')
    with pytest.raises(InputFileError, match="'winter-tyre' is not a tyre preset"):
        read_tyre_file(tyre_file)


def test_axle_stiffness_is_twice_the_tyre_stiffness_in_the_vehicle_file(tmp_path):
    path = tmp_path / "car.toml"
    cornering.write_vehicle_file(cornering.load_preset(cornering.DEFAULT_PRESET), path)
    vehicle = save_axle_stiffness(path, "rear", 61000.0)
    again = cornering.read_vehicle_file(path)
    # an axle of the one-track model lumps its two tyres
    assert again.cornering_stiffness_rear == pytest.approx(122000.0)
    assert again.cornering_stiffness_front == vehicle.cornering_stiffness_front
    text = vehicle_text_with_axle_stiffness(cornering.vehicle_to_toml_text(again), "front", 50000.0)
    assert cornering.vehicle_from_toml_text(text).cornering_stiffness_front == pytest.approx(1e5)


def test_old_names_still_work_with_a_deprecation_warning():
    import vdlab.tyre_table as lab
    from vdlab.tyre_table import TableRigParameters, load_preset

    with pytest.warns(DeprecationWarning, match="TableRigParameters"):
        assert lab.RigParameters is TableRigParameters
    with pytest.warns(DeprecationWarning, match="load_preset"):
        assert lab.load_tyre_preset("passenger_tyre") == load_preset("passenger-tyre")
    # an underscore is read as a hyphen in every preset name
    assert load_preset("paper_rig") == lab.load_rig_preset("paper-rig")
    assert isinstance(load_preset("paper-rig"), TableRigParameters)
