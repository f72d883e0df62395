//! Interpolated coefficient table.
