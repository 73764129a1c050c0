"""fit-materials: rubber constants from test data (Yeoh P 1, Prony P 2), cord layers, Rayleigh
damping (P 5-6) -> RUN/materials.h5 (PHYSICS §1).

Modules: data (CSV readers), hyperelastic (models and their stresses), fit (least squares),
drucker (stability), prony (relaxation fit, tan δ), cords, rayleigh, stage, report.
"""
