//! Passive (K >= 0, B >= 0) optimisation — in progress.
