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


def _lifted(rows):
    """A class E point per seed that lost contact for 5 % of its window (and would pull the fits)."""
    return rows + [{**rows[0], "road.seed": seed, "road.surface": "iso8608_E", "iri_m_per_km": 30.0,
                    "contact_loss_fraction": 0.05, "crr_tyre_loss": 0.05, "crr_damper": 0.05,
                    "crr_signed": 0.05, "crr_effective": 0.5, "damper_linear_ratio": 0.9} for seed in (1, 2)]


def test_docs_tables_are_the_trend_rows_and_the_seed_intervals(load_script):
    """scripts/roughness_figure.py's slope table carries iri_trend's numbers (the lifted class E
    points not fitted), says "no trend" only where the slope's interval holds zero, and its class
    table gives the lifted points their own row with the seeds' Student-t interval (post/ensemble)."""
    from tirerr_cli.post.ensemble import t_interval

    rf = load_script("roughness_figure")
    rows = _lifted([{**r, "damper_linear_ratio": 1.0 + 0.1 * r["road.seed"]} for r in _rows()])
    # crr_signed of seed 2 alternates around seed 1's: no trend in IRI at 95 %
    for r in rows:
        if r["road.surface"] != "iso8608_E":
            r["crr_signed"] = 0.004 + (1e-3 if (r["road.seed"] + len(r["road.surface"])) % 2 else -1e-3)
    trend = iri_trend.trend_rows(rows, KEYS)
    lines = {ln.split(" | ")[1]: ln for ln in rf.slope_table(trend, iri_trend.seed_slope_rows(rows, KEYS)).splitlines()[2:]}
    for t in trend:
        ln = lines[t["metric"]]
        assert f"| {t['n_points']} |" in ln and t["n_points"] == 8          # the two lifted points left out
        assert f"{t['slope_per_iri']:.2e}" in ln and f"{t['slope_percent_of_flat']:+.3g}" in ln
        holds_zero = t["slope_ci95_low"] <= 0 <= t["slope_ci95_high"]
        assert ("no trend" in ln) == holds_zero
    assert "no trend" in lines["crr_signed"] and "no trend" not in lines["crr_tyre_loss"]

    table = rf.class_table(rows, KEYS).splitlines()[2:]
    lifted = [ln for ln in table if "not fitted" in ln]
    assert len(lifted) == 1 and "| 1,2 |" in lifted[0] and "**5.0 %**" in lifted[0]
    d = [ln for ln in table if "class D" in ln][0]
    t = t_interval([r["crr_tyre_loss"] for r in rows if r["road.surface"] == "iso8608_D"])
    assert f"{t['mean']:.4g} [{t['ci95_low']:.4g}, {t['ci95_high']:.4g}]" in d

    by_seed = rf.ratio_by_seed(rows)
    assert by_seed == ["60 km/h seed 1: A,C,D 1.10; E (contact lost) 0.90",
                       "60 km/h seed 2: A,C,D 1.20; E (contact lost) 0.90"]   # the smooth runway left out
