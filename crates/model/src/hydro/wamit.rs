//! WAMIT .1/.3 files.
