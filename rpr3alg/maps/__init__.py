"""Pictures of a slice and of the joint space: the traced singular curves, the assembly modes
over the slice, the figures, the mode-changing trajectory, the singularity surface."""
