"""The CRR-against-IRI figure with a measured road beside the classes (post/sweep_roughness.py):
the star is drawn and never fitted, and a road far rougher than the classes turns the IRI axis
logarithmic."""

from tirerr_cli.post import iri_trend, sweep_roughness

KEYS = ["road.seed", "vehicle.speed_kmh", "road.surface"]


def _rows():
    rows = []
    for s, iri in (("smooth_runway", 0.2), ("iso8608_A", 1.9), ("iso8608_C", 7.6), ("iso8608_D", 15.2)):
        for seed in (1, 2):
            x = iri * (1 + 0.05 * seed)
            rows.append({"road.seed": seed, "vehicle.speed_kmh": 60, "road.surface": s, "status": "ok",
                         "iri_m_per_km": x, "contact_loss_fraction": 0.0, "crr_tyre_loss": 0.004 + 5e-5 * x,
                         "crr_damper": 2e-5 * x ** 2, "crr_signed": 0.004 + 1e-4 * x, "crr_effective": 0.004 + 5e-3 * x})
    return rows


def _measured(iri, lost=0.13):
    return ("belgian block", {"speed_kmh": 60.0, "iri_m_per_km": iri, "contact_loss_fraction": lost,
                              "crr_tyre_loss": 0.0155, "crr_damper": 0.039, "crr_signed": 0.052, "crr_effective": 0.31})


def test_log_axis_only_for_a_road_far_past_the_classes():
    rows = _rows()
    top = max(r["iri_m_per_km"] for r in rows)
    assert not sweep_roughness.log_iri_axis(rows, ())
    assert not sweep_roughness.log_iri_axis(rows, (_measured(1.9 * top),))
    assert sweep_roughness.log_iri_axis(rows, (_measured(2.1 * top),))


def test_measured_road_is_drawn_and_not_fitted(tmp_path):
    rows = _rows()
    before = [t["slope_per_iri"] for t in iri_trend.trend_rows(rows, KEYS)]
    (bare := tmp_path / "bare").mkdir()
    (star := tmp_path / "star").mkdir()
    plain = (bare / sweep_roughness.figure(rows, KEYS, bare)).read_bytes()
    # a measured road inside the classes' IRI range: the axis stays linear, only the star differs
    drawn = (star / sweep_roughness.figure(rows, KEYS, star, (_measured(10.0),))).read_bytes()
    assert drawn != plain
    again = (bare / sweep_roughness.figure(rows, KEYS, bare)).read_bytes()
    assert again == plain   # the same figure gives the same bytes: the difference is the star
    assert [t["slope_per_iri"] for t in iri_trend.trend_rows(rows, KEYS)] == before   # fits: the points only
