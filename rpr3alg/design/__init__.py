"""Design from the joint-space singularity surface: joint limits that keep the manipulator away
from every singularity, proved (:mod:`rpr3alg.design.joint_limits`)."""
