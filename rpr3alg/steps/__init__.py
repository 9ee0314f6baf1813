"""The paper's algorithm (Section 4.2, steps 1-7), one module a stage: derive, resultant,
factor, roots, backsub, cusps; the direct kinematics of the triple-solution check; and the
whole algorithm for one slice in memory (``pipeline.analyse_slice``)."""
