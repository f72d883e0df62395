//! Integration tests through the real `spamd` binary (one test binary, as
//! ripgrep does). Each module drives one subcommand.

mod support;

mod evaluate;
mod study;
mod time_domain;
