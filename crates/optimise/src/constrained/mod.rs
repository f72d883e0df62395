//! Constrained sub-problems (SOCP) — in progress.
