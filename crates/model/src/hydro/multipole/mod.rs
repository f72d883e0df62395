//! Multipole method (HYDRO.md) — in progress.
