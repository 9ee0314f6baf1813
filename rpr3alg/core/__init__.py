"""The ground every wing stands on: exact numbers from decimal text, the geometry, polynomials,
certified balls, artifacts and their sidecars, the errors, and the argument checks."""
