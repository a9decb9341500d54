"""The ABS page's new controls in process (real Panel widgets, no browser): the ECU
reference switch, a surface per drum side with the side forces, the heat map (its fields,
its cells against the core, its progress) and the R13 utilisation tab; the inputs in the
address and the saved session, and the lab report."""

import pytest
from page_actions import commit

from vdlab.abs_bench.conditions import apply_conditions
from vdlab.abs_bench.envelope import HEAT_MAP_TIME_STEP, evaluate_point
from vdlab.gui.abs_page import AbsPage
from vdlab.gui.abs_report import abs_section
from vdlab.gui.abs_state import AbsSession


@pytest.fixture(scope="module")
def page():
    # one page for the module (each run is a pair of stops): the tests below build on
    # each other's inputs only where they say so
    page = AbsPage(AbsSession(burst_seconds=0))
    page.experiments.sync()
    return page


@pytest.fixture(scope="module")
def small_map(page):
    # a 3 x 2 map: loads 2000-4000 N at 4 and 8 bar, the rest the paper rig's
    for key, value in (("map_x_from", 2000), ("map_x_to", 4000), ("map_x_points", 3),
                       ("map_y_from", 4), ("map_y_to", 8), ("map_y_points", 2)):  # fmt: skip
        commit(page.fields[key], value)
    page.experiments.start_heat_map()
    return page.state.heat_map


def _row(page, name):
    return next(row for row in page.state.results_rows() if row[0] == name)


def test_the_reference_switch_reaches_the_ecu(page):
    page.reference.value = "fifth-wheel"
    assert page.state.runs[True].parameters.ecu.reference == "fifth-wheel"
    assert page.state.query()["reference"] == "fifth-wheel"
    page.reference.value = "wheels"
    assert page.state.runs[True].parameters.ecu.reference == "wheels"


def test_a_surface_per_side_and_the_side_forces(page):
    # equal loads on one surface: the two sides brake alike (mirror symmetry)
    assert _row(page, "Braking force, left − right")[2:] == ("0", "0")
    page.surface_left.value = "asphalt-dry"
    run = page.state.runs[False]
    assert run.parameters.friction_left.name == "asphalt-dry"
    assert run.parameters.friction_right is None
    forces = run.side_forces()
    # ABS off locks every wheel: the asphalt side slides at mu(1) = 0.76, the drum side at
    # 0.15, about 5:1 once locked (4.5:1 over the whole stop with the pressure rise)
    assert 3.5 * forces["right"] < forces["left"] < 0.76 / 0.15 * forces["right"]
    assert _row(page, "Braking force, left − right")[2] == f"{forces['difference']:.0f}"
    page.surface_left.value = "same"
    assert page.state.runs[False].parameters.friction_left is None


def test_a_bad_heat_map_field_is_shown_with_its_label_and_unit(page):
    commit(page.fields["map_x_from"], "abc")
    message = page.fields["map_x_from"].message
    assert message.startswith("Heat map x: vertical load, all wheels from [N]: 'abc'")
    commit(page.fields["map_y_points"], 40)
    assert "Heat map y: points" in page.fields["map_y_points"].message
    assert "[2, 15]" in page.fields["map_y_points"].message
    runs = page.state.run_count
    commit(page.fields["initial_speed"], 13)  # a bad map field never stops a run
    assert page.state.run_count == runs + 1
    commit(page.fields["initial_speed"], 14)
    commit(page.fields["map_x_from"], 1000)
    commit(page.fields["map_y_points"], 7)
    assert page.fields["map_x_from"].message == page.fields["map_y_points"].message == ""


def test_the_heat_map_cells_are_the_core_points(page, small_map):
    assert small_map.finished and small_map.done_points == 6
    assert 'data-done="6"' in page.experiments.map_progress.object
    # a second way: the point at 4000 N, 8 bar evaluated on its own with full runs, at the
    # map's preview step (its accuracy against the rig's step: HEAT_MAP_TIME_STEP's docstring)
    rig = apply_conditions(page.state.validate(), vertical_load=4000.0, control_pressure=8e5,
                           time_step=HEAT_MAP_TIME_STEP)  # fmt: skip
    alone = evaluate_point(rig, {})
    gain = small_map.grid("gain")[1, 2]
    # the heat map's ABS-off stop is the locked slide in closed form: within 1 cm
    assert gain == pytest.approx(
        alone["stopping_distance_off"] - alone["stopping_distance_on"], abs=0.01
    )
    # the map's sweep and R13's full one bracket the lock pressure to 5 mbar each, at other
    # pressures: k_M within 0.1 % at the rig's step, 0.2 % at the coarser preview step
    assert small_map.grid("epsilon")[1, 2] == pytest.approx(alone["epsilon"], rel=2e-3)
    data = page.experiments.map_source.data
    assert len(data["gain"]) == 6 and data["epsilon_text"][5] == f"{alone['epsilon']:.2f}"


def test_the_utilisation_tab_shows_k_z_and_epsilon(page):
    page.experiments.start_utilisation()
    summary = page.state.utilisation
    assert summary["epsilon"] == pytest.approx(summary["z_abs"] / summary["k_peak"], rel=1e-12)
    # the sweep: no lock up to the lock pressure, a lock above it
    lock = summary["lock_pressure_bar"]
    assert all(locks == (p > lock) for p, locks, _ in summary["sweep"])
    shown = page.experiments.utilisation_pane.object
    assert f"{summary['epsilon']:.3f}" in shown and "k_peak" in shown


def test_the_address_and_the_saved_session_keep_the_new_inputs(page, small_map):
    page.surface_right.value = "snow"
    query = page.state.query()
    again = AbsSession()
    again.apply_query(query)
    assert again.query() == query
    assert again.conditions().friction_right.name == "snow"
    restored = AbsSession()
    restored.restore(page.state.to_saved())
    assert restored.heat_map.grid("gain").tolist() == small_map.grid("gain").tolist()
    assert restored.utilisation == page.state.utilisation
    bad = AbsSession()
    bad.apply_query({**query, "map_x_points": "nan", "reference": "radar"})
    assert "finite" in bad.errors["map_x_points"]
    assert bad.values["reference"] == "wheels"  # an unknown choice is not taken
    page.surface_right.value = "same"


def test_the_report_says_what_was_run(page, small_map):
    section = abs_section(page.state.to_saved())
    titles = [title for title, _ in section.blocks]
    assert any(title.startswith("Heat map (complete)") for title in titles)
    assert "Adhesion utilisation (UNECE R13 Annex 13)" in titles
    rig_table = section.blocks[0][1]
    assert "ECU reference speed" in rig_table and "Left drums&#x27; surface" in rig_table


def test_a_map_saved_while_filling_says_it_was_interrupted(page, small_map):
    saved = page.state.to_saved()
    saved["heat_map"]["groups_done"] = 1
    restored = AbsSession()
    restored.restore(saved)
    assert not restored.heat_map.finished
    assert "interrupted" in restored.heat_map.failed


def test_the_heat_map_fields_take_the_rigs_ranges(page):
    commit(page.fields["map_x_from"], 50)
    assert "[100, 20000] N" in page.fields["map_x_from"].message
    commit(page.fields["map_x_from"], 1000)
    assert page.fields["map_x_from"].message == ""
