"""tirerr: rolling resistance of a pneumatic tyre on an uneven road (Wei, Olatunbosun & Behroozi 2016)."""

__version__ = "0.1.0"
