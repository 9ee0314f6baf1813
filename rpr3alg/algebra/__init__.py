"""Generic exact algorithms the stages share, one subject a module: resultants by
interpolation (:mod:`.resultants`), polynomials over ``Q(h)`` and their norms (:mod:`.norms`),
the multi-modular discriminant (:mod:`.discriminant`, for :mod:`rpr3alg.sweeps.critical`),
polynomials over a number field (:mod:`.number_field`)."""
