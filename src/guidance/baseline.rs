//! Baseline guidance laws for side-by-side comparison: direct homing and a T-approach.
