"""The bands and limits the run report holds a simulation to, shared by the simulate section
(sim/report.py) and the summary card (report/card.py); below both, so imports run one way."""

from __future__ import annotations

# PHYSICS §6 plausibility bands and the check limits
BANDS = {
    "vertical_stiffness_n_per_mm": (180.0, 330.0),
    "static_deflection_mm": (12.0, 17.0),
    "footprint_length_mm": (110.0, 160.0),
}


STATIONARITY_LIMIT = 0.05  # relative drift of the per-revolution Fx mean and std (PHYSICS §5.3)
