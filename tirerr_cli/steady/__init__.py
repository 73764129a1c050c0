"""steady: the tyre's own flat-road loss from one loaded static state (the strain-cycle method,
PHYSICS §5.6), and the label conditions of ISO 28580 / Regulation (EU) 2020/740."""
